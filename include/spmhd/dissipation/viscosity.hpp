// SPDX-License-Identifier: MIT
// Artificial viscosity in the Riemann-solver-like signal-velocity form (Monaghan 1997; Price et al. 2018).
#pragma once

#include "spmhd/dissipation/concepts.hpp"
#include "spmhd/dissipation/switches.hpp"

#include <cmath>

namespace spmhd::dissipation {

/// Artificial viscosity with v_sig,a = alpha_a c_a + beta |v_ab . rhat| (Price et al. 2018, eqs. 39-41), c_a the
/// sound speed in hydro and the fast magnetosonic speed along rhat in MHD:
///   q^a_ab = -1/2 rho_a v_sig,a (v_ab . rhat)  for approaching pairs (v_ab . rhat < 0), else 0;
///   dv_a/dt -= sum_b m_b [ q^a_ab/(rho_a^2 Omega_a) F_ab(h_a) + q^b_ab/(rho_b^2 Omega_b) F_ab(h_b) ] rhat;
///   du_a/dt += -1/(Omega_a rho_a) sum_b m_b v_sig,a 1/2 (v_ab . rhat)^2 F_ab(h_a)   (Lambda_shock, >= 0).
/// The heating balances the kinetic energy removed pair by pair, so total energy is conserved.
/// With `Transverse = true` the term acts on the whole v_ab instead of its projection (v_ab . rhat) rhat
/// (Price & Monaghan 2004a/2005), damping the transverse velocity jumps of MHD shocks; the heating then uses
/// |v_ab|^2 so energy is still conserved, but the force is no longer central (angular momentum is not exact).
/// `Switch` sets alpha_a: switches::Constant, switches::MorrisMonaghan or switches::CullenDehnen.  The form is a
/// compile-time choice, so the pair loop computes only its own.
template <class Switch = switches::Constant, bool Transverse = false>
struct Viscosity {
    using category = tag::dissipation;
    using switch_type = Switch;
    static constexpr bool transverse = Transverse;

    Switch alpha_switch{};
    double beta = 2.0;

    void validate() const {
        if (!(beta >= 0 && beta <= 10))
            throw std::invalid_argument("dissipation::Viscosity: parameter beta = " + std::to_string(beta) +
                                        " is outside [0, 10]");
        if constexpr (requires { alpha_switch.validate(); }) alpha_switch.validate();
    }
    template <class PS> void initialise(PS& ps) const { alpha_switch.initialise(ps); }
    template <class PS> void update(PS& ps, typename PS::real_type dt) const { alpha_switch.update(ps, dt); }

    template <int Dim, int VDim, class Real>
    void pair(const Pair<Dim, VDim, Real>& p, Rates<VDim, Real>& r) const noexcept {
        if constexpr (requires { alpha_switch.pair(p, r); }) alpha_switch.pair(p, r);
        // branch-free (the force loop is vectorised): w = max(0, -v_ab.rhat) switches the term off for receding pairs
        const Real w = std::max(Real(0), -p.vdotr);
        const Real vsig_a = p.alpha_a * p.cf_a + Real(beta) * w;
        const Real vsig_b = p.alpha_b * p.cf_b + Real(beta) * w;
        const Real ga = Real(0.5) * vsig_a * (p.Fa * p.inv_OmRho_a);  // F/(rho Omega) <= 0
        const Real gb = Real(0.5) * vsig_b * (p.Fb * p.inv_OmRho_b);
        const Real mg = p.m_b * (ga + gb);
        if constexpr (Transverse) {  // along v_ab, for approaching pairs (without a branch: the loop is vectorised)
            const Real on = w > 0 ? Real(1) : Real(0);
            r.dv += (on * mg) * p.v_ab;
            r.du -= p.m_b * ga * (on * p.v_ab.squaredNorm());
        } else {  // along rhat: q^a/(rho_a^2 Omega_a) F_a = -1/2 v_sig,a (v.rhat) F_a/(rho_a Omega_a) = ga w
            r.dv.template head<Dim>() -= (mg * w) * p.rhat;
            r.du -= p.m_b * ga * (w * w);
        }
    }
};

}  // namespace spmhd::dissipation
