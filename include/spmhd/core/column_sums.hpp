// SPDX-License-Identifier: MIT
// Column sums: the totals of several columns of numbers at once, as the force loop takes its per-particle sums over
// the pair columns.  Each column is summed in 8 lane-wise partial sums, added in a fixed tree order, so a total
// depends only on the column's values and length (deterministic for any thread count); with AVX-512 the 8 columns'
// partial-sum vectors are reduced together (14 shuffles and 7 additions for 8 totals instead of a horizontal
// reduction each), in the same order as the scalar definition, so both give the same bits.
#pragma once

#include "spmhd/core/squared_distance.hpp"

#include <algorithm>
#include <cstddef>
#include <type_traits>
#if defined(__AVX512F__)
#include <immintrin.h>
#define SPMHD_COLUMN_SUMS_AVX512 1
#endif

namespace spmhd::simd {

namespace detail {
/// The scalar definition: lane l of column k sums columns[k][8 i + l] over whole groups, then the last group's lanes
/// below n; the total is ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)).
template <class Real>
void column_sums_scalar(const Real* const* columns, std::size_t ncols, std::size_t n, Real* out) noexcept {
    const std::size_t full = n / 8 * 8;
    for (std::size_t k = 0; k < ncols; ++k) {
        Real s[8] = {};
        const Real* c = columns[k];
        for (std::size_t j = 0; j < full; j += 8)
            for (std::size_t l = 0; l < 8; ++l) s[l] += c[j + l];
        if (full < n)  // (+0 in the lanes past n, as the vector path's zero-masked load adds)
            for (std::size_t l = 0; l < 8; ++l) s[l] += full + l < n ? c[full + l] : Real(0);
        out[k] = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
    }
}
/// The scalar definition of column_products: lane l of product (i, k) sums u[i][8 g + l] v[k][8 g + l] over whole
/// groups g (multiply_add), then the last group's lanes below n; the lanes are added as in column_sums_scalar.
template <class Real>
void column_products_scalar(const Real* const* u, std::size_t nu, const Real* const* v, std::size_t nv, std::size_t n,
                            Real* out) noexcept {
    const std::size_t full = n / 8 * 8;
    for (std::size_t i = 0; i < nu; ++i)
        for (std::size_t k = 0; k < nv; ++k) {
            Real s[8] = {};
            for (std::size_t j = 0; j < full; j += 8)
                for (std::size_t l = 0; l < 8; ++l) s[l] = multiply_add(u[i][j + l], v[k][j + l], s[l]);
            if (full < n)  // (0 x 0 in the lanes past n, as the vector path's zero-masked loads give)
                for (std::size_t l = 0; l < 8; ++l)
                    s[l] = full + l < n ? multiply_add(u[i][full + l], v[k][full + l], s[l])
                                        : multiply_add(Real(0), Real(0), s[l]);
            out[i * nv + k] = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
        }
}
#if defined(SPMHD_COLUMN_SUMS_AVX512)
/// out[c] = the total of the 8 lanes of s[c], c < m <= 8, in the scalar definition's order: (l0 + l1), then + (l2 +
/// l3), ...; the 8 vectors are reduced together (14 shuffles and 7 additions for 8 totals).
inline void store_lane_totals(const __m512d (&s)[8], std::size_t m, double* out) noexcept {
    const __m512i pair_lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
    const __m512i pair_hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    const __m512i half_lo = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0);
    const __m512i half_hi = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
    __m512d t[4];
    const __mmask8 all = 0xFF;  // (zero-masking forms: GCC 12 warns of the plain ones' undefined source)
    for (int i = 0; i < 4; ++i)  // [a01 b01 a23 b23 a45 b45 a67 b67] for columns a = 2i, b = 2i + 1
        t[i] = _mm512_add_pd(_mm512_maskz_unpacklo_pd(all, s[2 * i], s[2 * i + 1]),
                             _mm512_maskz_unpackhi_pd(all, s[2 * i], s[2 * i + 1]));
    __m512d u[2];
    for (int i = 0; i < 2; ++i)  // [a0123 b c d a4567 b c d] for columns a .. d = 4i .. 4i + 3
        u[i] = _mm512_add_pd(_mm512_permutex2var_pd(t[2 * i], pair_lo, t[2 * i + 1]),
                             _mm512_permutex2var_pd(t[2 * i], pair_hi, t[2 * i + 1]));
    const __m512d total = _mm512_add_pd(_mm512_permutex2var_pd(u[0], half_lo, u[1]),
                                        _mm512_permutex2var_pd(u[0], half_hi, u[1]));
    _mm512_mask_storeu_pd(out, static_cast<__mmask8>((1u << m) - 1u), total);
}
#endif
}  // namespace detail

#if defined(SPMHD_COLUMN_SUMS_AVX512)
namespace detail {
/// The lane-wise partial sums of M columns (M <= 8, known at compile time, so that the M sums stay in registers):
/// one pass over the groups of 8, the columns side by side, then the masked tail.
template <std::size_t M>
void column_block_sums(const double* const* columns, std::size_t full, __mmask8 tail, double* out) noexcept {
    __m512d s[8];
    for (std::size_t c = 0; c < 8; ++c) s[c] = _mm512_setzero_pd();
    for (std::size_t j = 0; j < full; j += 8)
        for (std::size_t c = 0; c < M; ++c) s[c] = _mm512_add_pd(s[c], _mm512_loadu_pd(columns[c] + j));
    if (tail)
        for (std::size_t c = 0; c < M; ++c) s[c] = _mm512_add_pd(s[c], _mm512_maskz_loadu_pd(tail, columns[c] + full));
    store_lane_totals(s, M, out);
}
}  // namespace detail
#endif

/// out[k] = sum_{j < n} columns[k][j] for k < ncols.  A column is read in whole groups of 8, up to index
/// roundup8(n) - 1; the entries past n are not added (they may hold anything).
template <class Real>
void column_sums(const Real* const* columns, std::size_t ncols, std::size_t n, Real* out) noexcept {
#if defined(SPMHD_COLUMN_SUMS_AVX512)
    if constexpr (std::is_same_v<Real, double>) {
        const std::size_t full = n / 8 * 8;
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - full)) - 1u);
        for (std::size_t k0 = 0; k0 < ncols; k0 += 8) {
            const double* const* c = columns + k0;
            switch (std::min<std::size_t>(8, ncols - k0)) {  // (the block's width at compile time)
            case 1: detail::column_block_sums<1>(c, full, tail, out + k0); break;
            case 2: detail::column_block_sums<2>(c, full, tail, out + k0); break;
            case 3: detail::column_block_sums<3>(c, full, tail, out + k0); break;
            case 4: detail::column_block_sums<4>(c, full, tail, out + k0); break;
            case 5: detail::column_block_sums<5>(c, full, tail, out + k0); break;
            case 6: detail::column_block_sums<6>(c, full, tail, out + k0); break;
            case 7: detail::column_block_sums<7>(c, full, tail, out + k0); break;
            default: detail::column_block_sums<8>(c, full, tail, out + k0); break;
            }
        }
        return;
    }
#endif
    detail::column_sums_scalar(columns, ncols, n, out);
}

#if defined(SPMHD_COLUMN_SUMS_AVX512)
namespace detail {
/// column_products for NU x NV products known at compile time, so that the NU NV lane-wise sums stay in registers.
template <std::size_t NU, std::size_t NV>
void column_block_products(const double* const* u, const double* const* v, std::size_t full, __mmask8 tail,
                           double* out) noexcept {
    constexpr std::size_t P = NU * NV;
    __m512d s[16];
    for (auto& lanes : s) lanes = _mm512_setzero_pd();
    auto add_group = [&](std::size_t j, __mmask8 lanes) {
        __m512d uj[NU], vj[NV];
        for (std::size_t i = 0; i < NU; ++i) uj[i] = _mm512_maskz_loadu_pd(lanes, u[i] + j);
        for (std::size_t k = 0; k < NV; ++k) vj[k] = _mm512_maskz_loadu_pd(lanes, v[k] + j);
        for (std::size_t i = 0; i < NU; ++i)
            for (std::size_t k = 0; k < NV; ++k) s[i * NV + k] = _mm512_fmadd_pd(uj[i], vj[k], s[i * NV + k]);
    };
    for (std::size_t j = 0; j < full; j += 8) add_group(j, 0xFF);
    if (tail) add_group(full, tail);
    __m512d low[8], high[8];
    for (std::size_t p = 0; p < 8; ++p) low[p] = s[p], high[p] = s[p + 8];
    store_lane_totals(low, std::min<std::size_t>(P, 8), out);
    if constexpr (P > 8) store_lane_totals(high, P - 8, out + 8);
}
}  // namespace detail
#endif

/// out[i nv + k] = sum_{j < n} u[i][j] v[k][j] for i < nu <= 3, k < nv <= 3: the sums of a 3 x 3 outer product over
/// the pairs (e.g. the field gradient sum_b w_b (B_a - B_b) rhat^T) from its 3 + 3 factor columns, instead of 9
/// product columns.  Read like column_sums (whole groups of 8; the entries past n are not added); each product's 8
/// lanes are summed by fused multiply-adds where the target has them and added in column_sums' order, the same bits
/// on either path (detail::column_products_scalar).
template <class Real>
void column_products(const Real* const* u, std::size_t nu, const Real* const* v, std::size_t nv, std::size_t n,
                     Real* out) noexcept {
#if defined(SPMHD_COLUMN_SUMS_AVX512)
    if constexpr (std::is_same_v<Real, double>) {
        const std::size_t full = n / 8 * 8;
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - full)) - 1u);
        switch (nu * 4 + nv) {  // (the sizes at compile time)
        case 5: detail::column_block_products<1, 1>(u, v, full, tail, out); break;
        case 6: detail::column_block_products<1, 2>(u, v, full, tail, out); break;
        case 7: detail::column_block_products<1, 3>(u, v, full, tail, out); break;
        case 9: detail::column_block_products<2, 1>(u, v, full, tail, out); break;
        case 10: detail::column_block_products<2, 2>(u, v, full, tail, out); break;
        case 11: detail::column_block_products<2, 3>(u, v, full, tail, out); break;
        case 13: detail::column_block_products<3, 1>(u, v, full, tail, out); break;
        case 14: detail::column_block_products<3, 2>(u, v, full, tail, out); break;
        case 15: detail::column_block_products<3, 3>(u, v, full, tail, out); break;
        default: break;  // (no products)
        }
        return;
    }
#endif
    detail::column_products_scalar(u, nu, v, nv, n, out);
}

/// max(0, max_{j < n} c[j]): the largest entry of a column of non-negative numbers (e.g. signal speeds), 0 when n = 0.
/// Read like column_sums (whole groups of 8; the entries past n are left out, they may hold anything).  A maximum does
/// not depend on the order, so both paths give the same bits.
template <class Real>
Real column_max(const Real* c, std::size_t n) noexcept {
#if defined(SPMHD_COLUMN_SUMS_AVX512)
    if constexpr (std::is_same_v<Real, double>) {
        const std::size_t full = n / 8 * 8;
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - full)) - 1u);
        __m512d m = _mm512_setzero_pd();
        const __mmask8 all = 0xFF;  // (the zero-masking form: GCC 12 warns of the plain one's undefined source)
        for (std::size_t j = 0; j < full; j += 8) m = _mm512_maskz_max_pd(all, _mm512_loadu_pd(c + j), m);
        if (tail) m = _mm512_maskz_max_pd(all, _mm512_maskz_loadu_pd(tail, c + full), m);  // (+0 past n: m >= 0)
        alignas(64) double lanes[8];  // (not _mm512_reduce_max_pd: GCC 12 warns inside it with -Wall)
        _mm512_store_pd(lanes, m);
        double most = lanes[0];
        for (int l = 1; l < 8; ++l) most = lanes[l] > most ? lanes[l] : most;
        return most;
    }
#endif
    Real m = 0;
    for (std::size_t j = 0; j < n; ++j) m = c[j] > m ? c[j] : m;
    return m;
}

}  // namespace spmhd::simd
