// SPDX-License-Identifier: MIT
// The force loop's neighbour record: the fields of a neighbour b that the pair terms read, one row per particle.
#pragma once

#include "spmhd/core/particles.hpp"
#include "spmhd/divb/policies.hpp"

#include <algorithm>
#include <cstddef>

namespace spmhd::hydro::detail {

/// The cleaning field of particle a as the pair terms use it: c_h psi with the variable cleaning speed (Tricco, Price
/// & Bate 2016), psi with Dedner's or the constrained cleaning, zero without cleaning.
template <class Phys, int Dim, int VDim, class Real>
Real cleaning_psi(const ParticleData<Dim, VDim, Real>& ps, index_t a) noexcept {
    constexpr divb::Kind clean = Phys::divb_kind;
    if constexpr (clean == divb::Kind::constrained_varspeed) return ps.ch[a] * ps.psi[a];
    else if constexpr (clean == divb::Kind::dedner || clean == divb::Kind::constrained) return ps.psi[a];
    else return Real(0);
}

/// The fields of a neighbour b that the force loop reads, as one record per particle: the rows that
/// simd::gather_transpose turns into the pair loop's contiguous neighbour columns (x and v and B take 3 slots
/// whatever Dim and VDim; hinv is 1/h, so that the pair loop multiplies instead of dividing; psi is the cleaning
/// field as the pair term uses it: c_h psi with variable speed).
template <class Phys>
struct NeighbourRecord {
    static constexpr std::size_t x = 0, hinv = 3, v = 4, m = 7, rho = 8, omega = 9, P = 10, cs = 11, u = 12, alpha = 13,
                                 divv = 14, B = 15, alphaB = 18, psi = 19, D = 20;
    static constexpr std::size_t fields = Phys::nonideal_in_force_loop ? 23 : Phys::magnetic ? 20 : 15;
    /// Records start every 8 numbers (64 bytes: 8 doubles) on a cache-line-aligned array, so that each of the
    /// transpose's 64-byte loads lies in one cache line.  (Every 4 numbers, half of the MHD records, 20 numbers, began
    /// mid-line and their loads straddled two lines: the force phase took 1.5-2.4% longer at 32^3, 64^3 and 1000:1;
    /// the 4 numbers of padding cost 32 bytes per particle.)
    static constexpr std::size_t stride = (fields + 7) / 8 * 8;

    template <int Dim, int VDim, class Real>
    static void fill(const ParticleData<Dim, VDim, Real>& ps, index_t b, Real* rec) noexcept {
        for (int k = 0; k < 3; ++k) rec[x + k] = k < Dim ? ps.x(b, std::min(k, Dim - 1)) : Real(0);
        for (int k = 0; k < 3; ++k) rec[v + k] = k < VDim ? ps.v(b, std::min(k, VDim - 1)) : Real(0);
        rec[hinv] = Real(1) / ps.h[b]; rec[m] = ps.m[b]; rec[rho] = ps.rho[b]; rec[omega] = ps.omega[b]; rec[P] = ps.P[b];
        rec[cs] = ps.cs[b]; rec[u] = ps.u[b]; rec[alpha] = ps.alpha[b]; rec[divv] = ps.divv[b];
        if constexpr (Phys::magnetic) {
            for (int k = 0; k < 3; ++k) rec[B + k] = k < VDim ? ps.B(b, std::min(k, VDim - 1)) : Real(0);
            rec[alphaB] = ps.alphaB[b];
            rec[psi] = cleaning_psi<Phys>(ps, b);
        }
        if constexpr (Phys::nonideal_in_force_loop)
            for (int k = 0; k < 3; ++k) rec[D + k] = k < VDim ? ps.D(b, std::min(k, VDim - 1)) : Real(0);
    }
};
}  // namespace spmhd::hydro::detail
