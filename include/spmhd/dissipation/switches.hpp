// SPDX-License-Identifier: MIT
// Viscosity switches: constant alpha, Morris & Monaghan (1997), Cullen & Dehnen (2010).
#pragma once

#include "spmhd/core/particles.hpp"
#include "spmhd/hydro/pair.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace spmhd::switches {

namespace detail {
inline void require_range(const char* who, const char* name, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi))
        throw std::invalid_argument(std::string(who) + ": parameter " + name + " = " + std::to_string(value) +
                                    " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
}  // namespace detail

/// alpha_a = alpha for every particle, for all time.
struct Constant {
    double alpha = 1.0;

    void validate() const { detail::require_range("switches::Constant", "alpha", alpha, 0.0, 10.0); }
    template <class PS> void initialise(PS& ps) const { ps.alpha.setConstant(alpha); }
    template <class PS> void update(PS&, typename PS::real_type) const {}
};

/// Morris & Monaghan (1997) with the Rosswog et al. (2000) limiter, as in Price (2012, eq. 104):
///   d alpha/dt = -(alpha - alpha_min)/tau + max(-div v, 0) (alpha_max - alpha),  tau = h / (sigma c_s).
/// The ODE is linear in alpha over a step, so it is advanced exactly for frozen coefficients.
struct MorrisMonaghan {
    double alpha_min = 0.1;
    double alpha_max = 1.0;
    double sigma = 0.1;  ///< decay constant: alpha relaxes over ~ h/(sigma c_s), i.e. 1/sigma smoothing lengths

    void validate() const {
        detail::require_range("switches::MorrisMonaghan", "alpha_min", alpha_min, 0.0, alpha_max);
        detail::require_range("switches::MorrisMonaghan", "alpha_max", alpha_max, alpha_min, 10.0);
        detail::require_range("switches::MorrisMonaghan", "sigma", sigma, 1e-6, 10.0);
    }
    template <class PS> void initialise(PS& ps) const { ps.alpha.setConstant(alpha_max); }
    template <class PS> void update(PS& ps, typename PS::real_type dt) const {
        using Real = typename PS::real_type;
        const index_t n = ps.size();
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            if (ps.is_fixed(a)) continue;
            const Real inv_tau = Real(sigma) * ps.cs[a] / ps.h[a];
            const Real source = std::max(-ps.divv[a], Real(0));
            const Real k = inv_tau + source;
            if (!(k > 0)) continue;
            const Real alpha_eq = (inv_tau * Real(alpha_min) + source * Real(alpha_max)) / k;
            ps.alpha[a] = alpha_eq + (ps.alpha[a] - alpha_eq) * std::exp(-k * dt);
        }
    }
};

/// Cullen & Dehnen (2010) switch, in the form of Price et al. (2018, eqs. 47-51):
///   alpha_loc = alpha_max h^2 A / (c_s^2 + h^2 A),  A = xi max(-d(div v)/dt, 0),
///   xi = |2(1-R)^4 div v|^2 / (|2(1-R)^4 div v|^2 + tr(S S^T)),  R_a = (1/rho_a) sum_b sign(div v_b) m_b W_ab(h_a);
///   alpha = alpha_loc if alpha < alpha_loc, else it decays to alpha_loc on tau = h / (sigma c_s).
/// d(div v)/dt is the difference of div v between the last two density passes over the time drifted between them
/// (Cullen & Dehnen 2010, section 3), ParticleData::ddivv_dt, kept by the System.
struct CullenDehnen {
    double alpha_min = 0.0;
    double alpha_max = 1.0;
    double sigma = 0.1;

    void validate() const {
        detail::require_range("switches::CullenDehnen", "alpha_min", alpha_min, 0.0, alpha_max);
        detail::require_range("switches::CullenDehnen", "alpha_max", alpha_max, alpha_min, 10.0);
        detail::require_range("switches::CullenDehnen", "sigma", sigma, 1e-6, 10.0);
    }
    template <class PS> void initialise(PS& ps) const { ps.alpha.setConstant(alpha_max); }
    /// Pair sum for R_a (without the 1/rho_a).
    template <int Dim, int VDim, class Real>
    void pair(const Pair<Dim, VDim, Real>& p, Rates<VDim, Real>& r) const noexcept {
        r.switch_sum += p.divv_sign_b * p.m_b * p.Wa;
    }
    template <class PS> void update(PS& ps, typename PS::real_type dt) const {
        using Real = typename PS::real_type;
        const index_t n = ps.size();
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            if (ps.is_fixed(a)) continue;
            const Real ddivv_dt = ps.ddivv_dt[a];
            const Real self = ps.divv[a] < 0 ? -ps.w_self[a] : ps.w_self[a];
            const Real R = (ps.switch_sum[a] + self) / ps.rho[a];
            // (1 - R)^4 by two squarings: std::pow took ~a fifth of the update phase
            const Real one_minus_R = std::max(Real(1) - R, Real(0)), square = one_minus_R * one_minus_R;
            const Real lim = Real(2) * (square * square) * ps.divv[a];
            const Real lim2 = lim * lim;
            const Real xi = lim2 + ps.shear2[a] > 0 ? lim2 / (lim2 + ps.shear2[a]) : Real(0);
            const Real A = xi * std::max(-ddivv_dt, Real(0));
            const Real h2A = ps.h[a] * ps.h[a] * A;
            const Real c2 = ps.cs[a] * ps.cs[a];
            const Real alpha_loc = std::max(Real(alpha_min), Real(alpha_max) * h2A / (c2 + h2A));
            if (ps.alpha[a] < alpha_loc) ps.alpha[a] = alpha_loc;
            else {
                const Real inv_tau = Real(sigma) * ps.cs[a] / ps.h[a];
                ps.alpha[a] = alpha_loc + (ps.alpha[a] - alpha_loc) * std::exp(-dt * inv_tau);
            }
        }
    }
};

}  // namespace spmhd::switches
