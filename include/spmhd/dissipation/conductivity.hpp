// SPDX-License-Identifier: MIT
// Artificial thermal conductivity (Price 2008; Price et al. 2018).
#pragma once

#include "spmhd/dissipation/concepts.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace spmhd::dissipation {

/// Artificial conductivity with v_sig^u = sqrt(|P_a - P_b| / rho_ab), rho_ab = (rho_a + rho_b)/2 (Price 2008, eq. 28;
/// Price et al. 2018, eq. 43):
///   du_a/dt += sum_b m_b alpha_u v_sig^u (u_a - u_b) 1/2 [ F_ab(h_a)/(Omega_a rho_a) + F_ab(h_b)/(Omega_b rho_b) ].
/// Antisymmetric in a <-> b, so it only moves energy between particles: total energy is conserved.
struct Conductivity {
    using category = tag::dissipation;
    double alpha_u = 1.0;

    void validate() const {
        if (!(alpha_u >= 0 && alpha_u <= 10))
            throw std::invalid_argument("dissipation::Conductivity: parameter alpha_u = " + std::to_string(alpha_u) +
                                        " is outside [0, 10]");
    }

    template <int Dim, int VDim, class Real>
    void pair(const Pair<Dim, VDim, Real>& p, Rates<VDim, Real>& r) const noexcept {
        const Real vsig_u = std::sqrt(std::abs(p.P_a - p.P_b) * Real(2) / (p.rho_a + p.rho_b));
        r.du += p.m_b * Real(alpha_u) * vsig_u * (p.u_a - p.u_b) * Real(0.5) *
                (p.Fa * p.inv_OmRho_a + p.Fb * p.inv_OmRho_b);
    }
};

}  // namespace spmhd::dissipation
