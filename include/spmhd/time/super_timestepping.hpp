// SPDX-License-Identifier: MIT
// Super-timestepping of the parabolic non-ideal MHD terms: second-order Runge-Kutta-Legendre (RKL2) super-steps
// (Meyer, Balsara & Aslam 2012, MNRAS 422, 2102; 2014, JCP 257, 594) Strang-split inside the kick-drift-kick leapfrog.
#pragma once

#include "spmhd/core/errors.hpp"
#include "spmhd/nonideal/terms.hpp"
#include "spmhd/time/concepts.hpp"
#include "spmhd/time/leapfrog.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace spmhd {

namespace time::rkl2 {

/// RKL2 with s stages is stable (|R(z)| <= 1 on the negative real axis) for a step
///   tau <= dt_expl (s^2 + s - 2) / 4,
/// dt_expl the forward-Euler limit (|lambda| dt_expl <= 2) of the parabolic operator (Meyer et al. 2014, eq. 17).
inline double stable_ratio(int s) noexcept { return (double(s) * s + s - 2) / 4; }

/// The fewest stages s >= 2 with stable_ratio(s) >= ratio = tau / dt_expl:  s = ceil((sqrt(9 + 16 ratio) - 1)/2).
inline int stages(double ratio) {
    int s = std::max(2, int(std::ceil((std::sqrt(9 + 16 * std::max(ratio, 0.0)) - 1) / 2)));
    while (stable_ratio(s) < ratio) ++s;  // guard against round-off in the square root
    return s;
}

/// b_j = (j^2 + j - 2) / (2 j (j + 1)) for j >= 2, b_0 = b_1 = b_2 = 1/3.
inline double b(int j) noexcept { return j < 2 ? 1.0 / 3.0 : (double(j) * j + j - 2) / (2.0 * j * (j + 1)); }

/// Coefficients of stage j (2 <= j <= s) of
///   Y_j = mu Y_{j-1} + nu Y_{j-2} + (1 - mu - nu) Y_0 + mu_tilde tau M(Y_{j-1}) + gamma_tilde tau M(Y_0),
/// with Y_1 = Y_0 + mu_tilde_1 tau M(Y_0), mu_tilde_1 = b_1 w_1, w_1 = 4/(s^2 + s - 2)  (Meyer et al. 2014, eqs. 16-17):
///   mu = (2j - 1)/j b_j/b_{j-1},  nu = -(j - 1)/j b_j/b_{j-2},  mu_tilde = mu w_1,  gamma_tilde = -(1 - b_{j-1}) mu_tilde.
struct Stage {
    double mu, nu, mu_tilde, gamma_tilde;
};
inline double w1(int s) noexcept { return 4.0 / (double(s) * s + s - 2); }
inline double mu_tilde_1(int s) noexcept { return b(1) * w1(s); }
inline Stage stage(int j, int s) noexcept {
    const double mu = (2.0 * j - 1) / j * b(j) / b(j - 1), nu = -(j - 1.0) / j * b(j) / b(j - 2);
    const double mt = mu * w1(s);
    return {mu, nu, mt, -(1 - b(j - 1)) * mt};
}

/// The RKL2 amplification factor R(z) for y' = lambda y, z = lambda tau (tests: |R| <= 1, R = e^z + O(z^3)).
inline double amplification(double z, int s) noexcept {
    double y2 = 1, y1 = 1 + mu_tilde_1(s) * z;
    for (int j = 2; j <= s; ++j) {
        const Stage c = stage(j, s);
        const double y = c.mu * y1 + c.nu * y2 + (1 - c.mu - c.nu) + c.mu_tilde * z * y1 + c.gamma_tilde * z;
        y2 = y1;
        y1 = y;
    }
    return y1;
}

}  // namespace time::rkl2

/// Kick-drift-kick leapfrog with the parabolic non-ideal terms (Ohmic, ambipolar) super-timestepped, for a Physics
/// with nonideal::SuperTimestepping (which takes them out of compute_rates() and timestep()).  A step of dt is the
/// palindromic (Strang) composition
///   K(dt/2)  D(dt/2)  P(dt)  D(dt/2)  K(dt/2)
/// of the leapfrog's kick K and drift D with P, the flow of d(B/rho)/dt and du/dt from the parabolic terms alone at
/// fixed positions, density and smoothing lengths.  P(dt) is one RKL2 super-step (Meyer, Balsara & Aslam 2014) of
/// s stages, s the fewest with dt <= dt_par (s^2 + s - 2)/4, dt_par = safety x C_nimhd min h^2/eta at its start;
/// each stage is one System::compute_diffusion_rates().  The density and neighbour list are recomputed once at the
/// midpoint positions for P (a density pass, no force loop), and held fixed over its stages.
/// Why not P(dt/2) KDK(dt) P(dt/2): its opening kick would use forces from before the first P(dt/2) (stale B and u;
/// first order) unless the forces were recomputed, a second full evaluation a step.  Here the opening kick's forces
/// are those of the state they act on, the closing kick's are computed after P, so there is one force evaluation a
/// step and the splitting is second order; the merged P(dt) also needs sqrt(2) fewer stages than two P(dt/2).
/// Each RKL2 stage conserves m (u + B^2/(2 rho)) exactly in space (the same pair terms as the force loop); in time
/// the super-step conserves it to its truncation error.
class SuperTimestepLeapfrog {
public:
    using category = time::split_tag;

    template <class Sys>
    void do_step(Sys& sys, typename Sys::real_type dt) {
        using P = typename Sys::physics_type;
        static_assert(P::super_timestepping,
                      "spmhd::SuperTimestepLeapfrog: the Physics needs the nonideal::SuperTimestepping option");
        const double dt_explicit = std::min(double(sys.timestep()), double(sys.parabolic_timestep()));
        explicit_steps_ += double(dt) / dt_explicit;
        sys.kick(dt / 2);
        sys.drift(dt / 2);
        sys.compute_density_and_neighbours();
        ++density_evaluations_;
        super_step(sys, dt);
        kdk_.finish(sys, dt, dt / 2);
        ++force_evaluations_;
    }

    /// One step of the largest stable size of the explicit (non-parabolic) terms.
    template <class Sys>
    void step(Sys& sys) { do_step(sys, sys.timestep()); }

    /// Force evaluations (System::compute_rates: density, neighbours and the full force loop): one a step.
    long force_evaluations() const noexcept { return force_evaluations_; }
    /// Midpoint density passes (System::compute_density_and_neighbours, no force loop): one a step.
    long density_evaluations() const noexcept { return density_evaluations_; }
    /// Parabolic-rate evaluations (System::compute_diffusion_rates: a curl and a pair loop): the RKL2 stages.
    long diffusion_evaluations() const noexcept { return diffusion_evaluations_; }
    /// RKL2 super-steps (one a step, more where one would need more than SuperTimestepping::max_stages stages).
    long super_steps() const noexcept { return super_steps_; }
    /// The most stages a super-step has used.
    int max_stages_used() const noexcept { return max_stages_used_; }
    /// Steps a fully explicit leapfrog would have taken over the same interval: sum over steps of
    /// dt / min(timestep(), parabolic_timestep()), each from the state at the start of the step.
    double explicit_steps() const noexcept { return explicit_steps_; }

    // --- checkpoint/restart: the counters are the only state carried from one step to the next ---
    struct Counters {
        long force_evaluations = 0, density_evaluations = 0, diffusion_evaluations = 0, super_steps = 0;
        int max_stages_used = 0;
        double explicit_steps = 0;
    };
    Counters counters() const noexcept {
        return {force_evaluations_, density_evaluations_, diffusion_evaluations_, super_steps_, max_stages_used_,
                explicit_steps_};
    }
    void restore(const Counters& c) noexcept {
        force_evaluations_ = c.force_evaluations;
        density_evaluations_ = c.density_evaluations;
        diffusion_evaluations_ = c.diffusion_evaluations;
        super_steps_ = c.super_steps;
        max_stages_used_ = c.max_stages_used;
        explicit_steps_ = c.explicit_steps;
    }

private:
    using Vectors = Eigen::Array<double, Eigen::Dynamic, 3, Eigen::ColMajor>;
    using Scalars = Eigen::Array<double, Eigen::Dynamic, 1>;

    /// P(tau): RKL2 on (B/rho, u) of the free particles; M the parabolic rates of System::compute_diffusion_rates.
    template <class Sys>
    void super_step(Sys& sys, typename Sys::real_type tau) {
        const auto& opt = std::get<nonideal::SuperTimestepping>(sys.physics().terms);
        constexpr double inf = std::numeric_limits<double>::infinity();
        double dt_expl = opt.safety * evaluate(sys, m0B_, m0u_);  // M(Y_0)
        if (!(dt_expl < inf)) return;                              // every parabolic eta is zero
        // equal parts of at most max_stages stages each (one part unless the super-step is very long)
        const long parts = std::max(1L, long(std::ceil(double(tau) / (dt_expl * time::rkl2::stable_ratio(opt.max_stages)))));
        const double h = double(tau) / double(parts);
        for (long k = 0; k < parts; ++k) {
            if (k > 0) {
                dt_expl = opt.safety * evaluate(sys, m0B_, m0u_);
                if (!(dt_expl < inf)) return;
            }
            rkl2(sys, h, time::rkl2::stages(h / dt_expl));
            ++super_steps_;
        }
    }

    template <class Sys>
    double evaluate(Sys& sys, Vectors& dB, Scalars& du) {
        ++diffusion_evaluations_;
        const double dt_par = double(sys.compute_diffusion_rates(dB, du));
        if (!dB.allFinite() || !du.allFinite())
            throw PhysicsError(spmhd::detail::cat("spmhd::SuperTimestepLeapfrog: non-finite diffusion rates at t = ",
                                                  sys.time()));
        return dt_par;
    }

    /// One RKL2 super-step of s stages; on entry the particles hold Y_0 and m0B_, m0u_ hold M(Y_0).
    template <class Sys>
    void rkl2(Sys& sys, double tau, int s) {
        constexpr bool evolve_u = Sys::physics_type::eos_type::evolves_energy;
        max_stages_used_ = std::max(max_stages_used_, s);
        auto& ps = sys.particles();
        const auto n = ps.size();
        y0B_ = ps.Bevol;
        y0u_ = ps.u;
        y2B_ = y0B_;  // Y_{j-2}
        y2u_ = y0u_;
        const double mt1 = time::rkl2::mu_tilde_1(s) * tau;
        for (decltype(ps.size()) a = 0; a < n; ++a) {
            if (ps.is_fixed(a)) continue;
            ps.Bevol.row(a) += mt1 * m0B_.row(a);
            if constexpr (evolve_u) ps.u[a] += mt1 * m0u_[a];
        }
        for (int j = 2; j <= s; ++j) {
            evaluate(sys, mB_, mu_);  // M(Y_{j-1})
            const time::rkl2::Stage c = time::rkl2::stage(j, s);
            const double c0 = 1 - c.mu - c.nu, cm = c.mu_tilde * tau, cg = c.gamma_tilde * tau;
            for (decltype(ps.size()) a = 0; a < n; ++a) {
                if (ps.is_fixed(a)) continue;
                const Eigen::Array<double, 1, 3> B1 = ps.Bevol.row(a);
                ps.Bevol.row(a) = c.mu * B1 + c.nu * y2B_.row(a) + c0 * y0B_.row(a) + cm * mB_.row(a) + cg * m0B_.row(a);
                y2B_.row(a) = B1;
                if constexpr (evolve_u) {
                    const double u1 = ps.u[a];
                    ps.u[a] = c.mu * u1 + c.nu * y2u_[a] + c0 * y0u_[a] + cm * mu_[a] + cg * m0u_[a];
                    y2u_[a] = u1;
                }
            }
        }
    }

    time::detail::KickDriftKick kdk_;
    Vectors y0B_, y2B_, m0B_, mB_;
    Scalars y0u_, y2u_, m0u_, mu_;
    long force_evaluations_ = 0, density_evaluations_ = 0, diffusion_evaluations_ = 0, super_steps_ = 0;
    int max_stages_used_ = 0;
    double explicit_steps_ = 0;
};

}  // namespace spmhd
