// SPDX-License-Identifier: MIT
// The force loop's neighbour record: the fields of a neighbour b that the pair terms read, one row per particle.
#pragma once

#include "spmhd/core/particles.hpp"
#include "spmhd/divb/policies.hpp"
#include "spmhd/eos/concepts.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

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

/// x rounded to its leading 32 bits (sign, exponent and 20 bits of mantissa, to nearest: relative error at most
/// 2^-21): what a record's packed switch word gives back, and what the force loop takes for particle a's own switches,
/// so that both sides of a pair read the same values and the pair terms stay antisymmetric.
inline double round_to_32_bits(double x) noexcept {
    return std::bit_cast<double>((std::bit_cast<std::uint64_t>(x) + 0x80000000u) & 0xFFFFFFFF00000000u);
}
/// The viscosity and resistivity switches in one 64-bit word: alpha's leading 32 bits, then alpha_B's (each rounded,
/// round_to_32_bits), so that the MHD record takes 16 numbers, two cache lines, not 17.  Two instructions per 8 pairs
/// unpack them: a mask (alpha) and a shift (alpha_B).
inline double pack_switches(double alpha, double alphaB) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(round_to_32_bits(alpha)) |
                                 (std::bit_cast<std::uint64_t>(round_to_32_bits(alphaB)) >> 32));
}
inline double unpacked_alpha(double word) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(word) & 0xFFFFFFFF00000000u);
}
inline double unpacked_alphaB(double word) noexcept {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(word) << 32);
}

/// The fields of a neighbour b that the force loop reads, as one record per particle: the rows that
/// simd::gather_transpose turns into the pair loop's contiguous neighbour columns (x and v and B take 3 slots
/// whatever Dim and VDim; hinv is 1/h, so that the pair loop multiplies instead of dividing; psi is the cleaning
/// field as the pair term uses it: c_h psi with variable speed).  Three fields are folded into others:
/// - m carries the sign of div v (negative where div v < 0), all that Cullen & Dehnen's R needs (Pair::divv_sign_b);
/// - in MHD, in double precision, alpha and alpha_B share one number (pack_switches);
/// - with an equation of state that gives P and c_s from (rho, u) (eos::PressureFromEnergy), the MHD loop computes
///   them per pair from rho and u, and P and cs have no slot (`derived`).
/// So the MHD record with the ideal gas takes 16 numbers, 20 before: two cache lines instead of three, and the
/// transpose moves two 8 x 8 blocks per neighbour instead of three (force phase 0.93 at 64^3, 0.95 at 32^3 and at
/// 1000:1, scripts/ab-step.sh).
template <class Phys, class Real>
struct NeighbourRecord {
    static constexpr bool packed = Phys::magnetic && std::is_same_v<Real, double>;
    static constexpr bool derived = Phys::magnetic && eos::PressureFromEnergy<typename Phys::eos_type, Real>;
    static constexpr std::size_t x = 0, hinv = 3, v = 4, m = 7, rho = 8, omega = 9, u = 10, alpha = 11,
                                 alphaB = packed || !Phys::magnetic ? alpha : alpha + 1, P = alphaB + 1, cs = P + 1,
                                 B = derived ? P : cs + 1, psi = B + 3, D = psi + 1;
    static constexpr std::size_t fields = Phys::nonideal_in_force_loop ? D + 3 : Phys::magnetic ? psi + 1 : B;
    /// Records start every 8 numbers (64 bytes: 8 doubles) on a cache-line-aligned array, so that each of the
    /// transpose's 64-byte loads lies in one cache line.  (Every 4 numbers, half of the MHD records, then 20 numbers,
    /// began mid-line and their loads straddled two lines: the force phase took 1.5-2.4% longer at 32^3, 64^3 and
    /// 1000:1.)
    static constexpr std::size_t stride = (fields + 7) / 8 * 8;

    template <int Dim, int VDim>
    static void fill(const ParticleData<Dim, VDim, Real>& ps, index_t b, Real* rec) noexcept {
        for (int k = 0; k < 3; ++k) rec[x + k] = k < Dim ? ps.x(b, std::min(k, Dim - 1)) : Real(0);
        for (int k = 0; k < 3; ++k) rec[v + k] = k < VDim ? ps.v(b, std::min(k, VDim - 1)) : Real(0);
        rec[hinv] = Real(1) / ps.h[b];
        rec[m] = ps.divv[b] < 0 ? -ps.m[b] : ps.m[b];
        rec[rho] = ps.rho[b]; rec[omega] = ps.omega[b]; rec[u] = ps.u[b];
        if constexpr (packed) rec[alpha] = pack_switches(ps.alpha[b], ps.alphaB[b]);
        else rec[alpha] = ps.alpha[b];
        if constexpr (Phys::magnetic && !packed) rec[alphaB] = ps.alphaB[b];
        if constexpr (!derived) rec[P] = ps.P[b], rec[cs] = ps.cs[b];
        if constexpr (Phys::magnetic) {
            for (int k = 0; k < 3; ++k) rec[B + k] = k < VDim ? ps.B(b, std::min(k, VDim - 1)) : Real(0);
            rec[psi] = cleaning_psi<Phys>(ps, b);
        }
        if constexpr (Phys::nonideal_in_force_loop)
            for (int k = 0; k < 3; ++k) rec[D + k] = k < VDim ? ps.D(b, std::min(k, VDim - 1)) : Real(0);
    }
    /// The switches as the pair terms read them: a neighbour's, from its record's word (or words) in the transposed
    /// columns f[field][j].
    static Real alpha_of(const Real* const* f, std::size_t j) noexcept {
        if constexpr (packed) return unpacked_alpha(f[alpha][j]);
        else return f[alpha][j];
    }
    static Real alphaB_of(const Real* const* f, std::size_t j) noexcept {
        if constexpr (packed) return unpacked_alphaB(f[alpha][j]);
        else return f[alphaB][j];
    }
    /// The same from one record: particle a's own switches in the force loop, as its neighbours read them.
    static Real record_alpha(const Real* rec) noexcept {
        if constexpr (packed) return unpacked_alpha(rec[alpha]);
        else return rec[alpha];
    }
    static Real record_alphaB(const Real* rec) noexcept {
        if constexpr (packed) return unpacked_alphaB(rec[alpha]);
        else return rec[alphaB];
    }
    /// A switch's value as a record holds it (rounded where packed): what alpha_of and record_alpha give back.
    static Real own_switch(Real value) noexcept {
        if constexpr (packed) return round_to_32_bits(value);
        else return value;
    }
};
}  // namespace spmhd::hydro::detail
