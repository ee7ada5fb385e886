// SPDX-License-Identifier: MIT
// Kick-drift-kick leapfrog with a velocity predictor for velocity-dependent forces (Price et al. 2018, eqs. 64-68).
#pragma once

#include "spmhd/time/concepts.hpp"

#include <Eigen/Core>

namespace spmhd {

namespace time::detail {

/// True when a Physics integrates its parabolic non-ideal terms by super-timestepping (only
/// SuperTimestepLeapfrog advances those).
template <class Phys>
inline constexpr bool super_timestepped = [] {
    if constexpr (requires { Phys::super_timestepping; }) return bool(Phys::super_timestepping);
    else return false;
}();

/// The second half of a kick-drift-kick step, after the opening half kick v^{1/2} = v^n + dt/2 a^n:
///   save v^{1/2}, u^{1/2}, (B/rho)^{1/2}, psi^{1/2};  drift by `drift_dt`;
///   predict v* = v^{1/2} + dt/2 a^n (and u*, B*, psi*) for the velocity-dependent terms;  compute_rates();
///   close v^{n+1} = v^{1/2} + dt/2 a^{n+1} (and u, B/rho, psi);  end_step(dt).
class KickDriftKick {
public:
    template <class Sys>
    void finish(Sys& sys, typename Sys::real_type dt, typename Sys::real_type drift_dt) {
        using P = typename Sys::physics_type;
        auto& ps = sys.particles();
        v_half_ = ps.v;
        u_half_ = ps.u;
        if constexpr (P::magnetic) { B_half_ = ps.Bevol; psi_half_ = ps.psi; }
        sys.drift(drift_dt);
        sys.kick(dt / 2);  // predicted v*, u* used by compute_rates
        sys.compute_rates();
        const auto n = ps.size();
#pragma omp parallel for schedule(static)
        for (decltype(ps.size()) a = 0; a < n; ++a) {
            if (ps.is_fixed(a)) continue;
            ps.v.row(a) = v_half_.row(a) + (dt / 2) * ps.a.row(a);
            if constexpr (P::eos_type::evolves_energy) ps.u[a] = u_half_[a] + (dt / 2) * ps.du[a];
            if constexpr (P::magnetic) {
                if constexpr (!P::euler_potentials) ps.Bevol.row(a) = B_half_.row(a) + (dt / 2) * ps.dBevol.row(a);
                ps.psi[a] = psi_half_[a] + (dt / 2) * ps.dpsi[a];
            }
        }
        sys.end_step(dt);
    }

private:
    Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic> v_half_, B_half_;
    Eigen::Array<double, Eigen::Dynamic, 1> u_half_, psi_half_;
};

}  // namespace time::detail

/// Kick-drift-kick leapfrog:
///   v^{1/2} = v^n + dt/2 a^n,  x^{n+1} = x^n + dt v^{1/2},
///   v* = v^{1/2} + dt/2 a^n   (prediction for the velocity-dependent terms),
///   a^{n+1} = a(x^{n+1}, v*),  v^{n+1} = v^{1/2} + dt/2 a^{n+1};   u and B/rho are advanced the same way.
/// Second order and time-reversible for velocity-independent forces.  One force evaluation (compute_rates) a step.
class Leapfrog {
public:
    using category = time::symplectic_tag;

    template <class Sys>
    void do_step(Sys& sys, typename Sys::real_type dt) {
        static_assert(!time::detail::super_timestepped<typename Sys::physics_type>,
                      "spmhd::Leapfrog: this Physics has nonideal::SuperTimestepping, whose parabolic terms only "
                      "spmhd::SuperTimestepLeapfrog advances");
        sys.kick(dt / 2);
        kdk_.finish(sys, dt, dt);
        ++force_evaluations_;
    }

    /// One step of the largest stable size.
    template <class Sys>
    void step(Sys& sys) { do_step(sys, sys.timestep()); }

    /// Number of force evaluations (System::compute_rates calls) so far: one a step.
    long force_evaluations() const noexcept { return force_evaluations_; }

    // --- checkpoint/restart: the counters are the only state carried from one step to the next ---
    struct Counters {
        long force_evaluations = 0;
    };
    Counters counters() const noexcept { return {force_evaluations_}; }
    void restore(const Counters& c) noexcept { force_evaluations_ = c.force_evaluations; }

private:
    time::detail::KickDriftKick kdk_;
    long force_evaluations_ = 0;
};

}  // namespace spmhd
