// SPDX-License-Identifier: MIT
// Pair and Rates: what a pair term may read about one interacting pair, and what it adds to particle a.
#pragma once

#include "spmhd/core/types.hpp"

namespace spmhd {

/// Everything a pair term may read, filled once per pair (a, b) by the force loop.
/// Kernel gradients: grad_a W_ab(h) = F(h) rhat with F = dW/dr <= 0 (Price 2012, eq. 22).
template <int Dim, int VDim, class Real = double>
struct Pair {
    index_t a, b;
    Vec<Dim, Real> rhat;     ///< (r_a - r_b) / |r_a - r_b|, minimum image
    Real r;                  ///< |r_ab|
    Vec<VDim, Real> v_ab;    ///< v_a - v_b (all VDim components)
    Real vdotr;              ///< v_ab . rhat (spatial components)
    Real Fa, Fb;             ///< dW/dr at h_a and at h_b
    Real Wa;                 ///< W(r_ab, h_a)
    Real m_b;
    Real h_a, h_b, rho_a, rho_b, Omega_a, Omega_b, P_a, P_b, cs_a, cs_b, u_a, u_b, alpha_a, alpha_b;
    Real divv_sign_b;        ///< the sign of the neighbour's div v, -1 (div v < 0) or +1 (Cullen & Dehnen's R_a)
    Real cf_a, cf_b;         ///< wave speed along rhat: sound speed (hydro) or fast magnetosonic speed (MHD)
    Vec<VDim, Real> B_a, B_b;  ///< magnetic fields (MHD; zero in hydro)
    Real alphaB_a, alphaB_b; ///< artificial-resistivity parameters (MHD)
    // (In MHD in double precision the force loop gives alpha and alpha_B rounded to 20 bits of mantissa, for a as for
    // b: hydro/neighbour_record.hpp.)
    /// 1/(Omega rho) and 1/rho of each particle, so that the pair terms multiply instead of divide (a division
    /// costs ~10 multiplications in a vectorised loop); set_reciprocals() fills them from rho and Omega.
    Real inv_OmRho_a, inv_OmRho_b, inv_rho_a, inv_rho_b;

    /// inv_OmRho = 1/(Omega rho), inv_rho = Omega inv_OmRho: the same expressions for a and b, so that a pair term
    /// is bitwise the same seen from either particle.
    void set_reciprocals() noexcept {
        inv_OmRho_a = Real(1) / (Omega_a * rho_a);
        inv_rho_a = Omega_a * inv_OmRho_a;
        inv_OmRho_b = Real(1) / (Omega_b * rho_b);
        inv_rho_b = Omega_b * inv_OmRho_b;
    }
};

/// What the pair terms accumulate for particle a (gather form: a only adds to its own sums).
template <int VDim, class Real = double>
struct Rates {
    Vec<VDim, Real> dv = Vec<VDim, Real>::Zero();  ///< dv_a/dt
    Real du = 0;                                    ///< du_a/dt
    Real vsig = 0;                                  ///< largest signal speed seen (timestep)
    Real switch_sum = 0;                            ///< free slot for a switch's pair sum
    Vec<VDim, Real> dBevol = Vec<VDim, Real>::Zero();  ///< d(B_a/rho_a)/dt (MHD)
};

}  // namespace spmhd
