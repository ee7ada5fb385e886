// SPDX-License-Identifier: MIT
// Artificial resistivity for SPMHD shocks (Price & Monaghan 2005; Price 2012; Tricco & Price 2013; Price et al. 2018).
#pragma once

#include "spmhd/dissipation/concepts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace spmhd {

namespace resistivity {

/// alpha_B,a = alpha_B for every particle.
struct Constant {
    double alpha_B = 1.0;
    void validate() const {
        if (!(alpha_B >= 0 && alpha_B <= 10))
            throw std::invalid_argument("resistivity::Constant: parameter alpha_B = " + std::to_string(alpha_B) +
                                        " is outside [0, 10]");
    }
    template <class PS> void initialise(PS& ps) const { ps.alphaB.setConstant(alpha_B); }
    template <class PS> void update(PS&, typename PS::real_type) const {}
};

/// Tricco & Price (2013) switch: alpha_B,a = min(h_a |grad B|_a / |B_a|, alpha_max), from the gradient of the last
/// force evaluation; it is ~ (h/L) in smooth flow and ~1 at discontinuities (0 where grad B = 0, alpha_max where B = 0
/// but its gradient is not).
struct TriccoPrice {
    double alpha_max = 1.0;
    void validate() const {
        if (!(alpha_max >= 0 && alpha_max <= 10))
            throw std::invalid_argument("resistivity::TriccoPrice: parameter alpha_max = " + std::to_string(alpha_max) +
                                        " is outside [0, 10]");
    }
    template <class PS> void initialise(PS& ps) const { update(ps, 0); }
    template <class PS> void update(PS& ps, typename PS::real_type) const {
        using Real = typename PS::real_type;
        const index_t n = ps.size();
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            const Real Bnorm = ps.B.row(a).matrix().norm();
            const Real x = ps.gradB[a] * ps.h[a];
            ps.alphaB[a] = x == 0 ? Real(0) : x < Real(alpha_max) * Bnorm ? x / Bnorm : Real(alpha_max);
        }
    }
};

/// v_sig,B = |v_ab x rhat_ab|: second order, zero for uniform or purely compressive flow (Price et al. 2018, eq. 45).
struct VelocityShear {
    template <int Dim, int VDim, class Real>
    static Real speed(const Pair<Dim, VDim, Real>& p) noexcept {
        return std::sqrt(std::max(Real(0), p.v_ab.squaredNorm() - p.vdotr * p.vdotr));
    }
};
/// v_sig,B = (c_f,a + c_f,b)/2, the fast-speed form of Price & Monaghan (2005): first order in smooth flow.
struct FastSpeed {
    template <int Dim, int VDim, class Real>
    static Real speed(const Pair<Dim, VDim, Real>& p) noexcept { return Real(0.5) * (p.cf_a + p.cf_b); }
};

}  // namespace resistivity

namespace dissipation {

/// Artificial resistivity (Price 2012, eqs. 104-105; Price et al. 2018, eqs. 43-44):
///   d(B_a/rho_a)/dt += sum_b m_b (alpha_ab/2) v_sig,B (B_a - B_b) G_ab,
///   du_a/dt         += -1/4 sum_b m_b alpha_ab v_sig,B |B_a - B_b|^2 G_ab,
///   G_ab = F_ab(h_a)/(Omega_a rho_a^2) + F_ab(h_b)/(Omega_b rho_b^2) <= 0,  alpha_ab = (alpha_B,a + alpha_B,b)/2,
/// so that the magnetic energy lost is exactly the heat gained.  `Switch` sets alpha_B (resistivity::Constant or
/// resistivity::TriccoPrice); `Signal` the signal speed (resistivity::VelocityShear or resistivity::FastSpeed).
template <class Switch = resistivity::Constant, class Signal = resistivity::VelocityShear>
struct Resistivity {
    using category = tag::dissipation;
    static constexpr bool needs_magnetic_field = true;
    Switch alpha_switch{};

    void validate() const { alpha_switch.validate(); }
    template <class PS> void initialise(PS& ps) const { alpha_switch.initialise(ps); }
    template <class PS> void update(PS& ps, typename PS::real_type dt) const { alpha_switch.update(ps, dt); }

    template <int Dim, int VDim, class Real>
    void pair(const Pair<Dim, VDim, Real>& p, Rates<VDim, Real>& r) const noexcept {
        const Real alpha = Real(0.5) * (p.alphaB_a + p.alphaB_b);
        const Real vsig = Signal::speed(p);
        const Real G = p.Fa * (p.inv_OmRho_a * p.inv_rho_a) + p.Fb * (p.inv_OmRho_b * p.inv_rho_b);  // F/(Omega rho^2)
        const Vec<VDim, Real> B_ab = p.B_a - p.B_b;
        const Real c = p.m_b * alpha * vsig * G;
        r.dBevol += Real(0.5) * c * B_ab;
        r.du -= Real(0.25) * c * B_ab.squaredNorm();
    }
};

}  // namespace dissipation
}  // namespace spmhd
