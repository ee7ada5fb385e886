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

/// A kick-drift-kick step after its opening: with the opening half kick v^{1/2} = v^n + open_dt a^n (open_dt = dt/2
/// for Leapfrog; 0 where the caller has kicked already, as SuperTimestepLeapfrog),
///   save v^{1/2}, u^{1/2}, (B/rho)^{1/2}, psi^{1/2};  drift by `drift_dt`;
///   predict v* = v^{1/2} + dt/2 a^n (and u*, B*, psi*) for the velocity-dependent terms;  compute_rates();
///   close v^{n+1} = v^{1/2} + dt/2 a^{n+1} (and u, B/rho, psi);  end_step(dt).
/// The kicks, the saving and the drift are one pass over the particles (System::kick_drift_predict), the closing
/// kick and end_step another (System::close_step).
class KickDriftKick {
public:
    template <class Sys>
    void finish(Sys& sys, typename Sys::real_type dt, typename Sys::real_type drift_dt,
                typename Sys::real_type open_dt = 0) {
        sys.kick_drift_predict(open_dt, drift_dt, dt / 2, half_);
        sys.compute_rates();
        sys.close_step(dt / 2, half_, dt);
    }

private:
    struct HalfStep {  // v, u, B/rho and psi at the half step
        Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic> v, Bevol;
        Eigen::Array<double, Eigen::Dynamic, 1> u, psi;
    };
    HalfStep half_;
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
        kdk_.finish(sys, dt, dt, dt / 2);  // the opening half kick in the same pass as the drift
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
