// SPDX-License-Identifier: MIT
// Stream compaction ("left-packing"): the elements of a column whose mask bit is set, written contiguously in order;
// with the masks it reads and the byte quantisation of the kept distances (the neighbour lists' tags).
#pragma once

#include "spmhd/core/squared_distance.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SPMHD_COMPRESS_AVX512 1
#endif

namespace spmhd::simd {

/// Compaction writes whole vectors: the output may be written up to `compress_slack` elements past the last kept
/// one, so an output buffer for n candidates holds n + compress_slack elements.
inline constexpr std::size_t compress_slack = 8;

/// Number of mask bytes for n elements: byte g holds the bits of elements 8g .. 8g + 7 (bit i for element 8g + i).
constexpr std::size_t mask_bytes(std::size_t n) noexcept { return (n + 7) / 8; }

/// mask bit j = (a[j] < bound), j < n; the bits past n in the last byte are 0.
inline void mask_less(const double* a, double bound, std::size_t n, std::uint8_t* mask) noexcept {
#if defined(SPMHD_COMPRESS_AVX512)
    const __m512d b = _mm512_set1_pd(bound);
    std::size_t g = 0;
    for (; 8 * g + 8 <= n; ++g) mask[g] = _mm512_cmp_pd_mask(_mm512_loadu_pd(a + 8 * g), b, _CMP_LT_OQ);
    if (8 * g < n) {
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - 8 * g)) - 1u);
        mask[g] = _mm512_mask_cmp_pd_mask(tail, _mm512_maskz_loadu_pd(tail, a + 8 * g), b, _CMP_LT_OQ);
    }
#else
    for (std::size_t g = 0; g < mask_bytes(n); ++g) {
        unsigned bits = 0;
        for (std::size_t i = 0; i < 8 && 8 * g + i < n; ++i) bits |= unsigned(a[8 * g + i] < bound) << i;
        mask[g] = static_cast<std::uint8_t>(bits);
    }
#endif
}

/// Clear mask bit j where index[j] == value, j < n (e.g. a particle's own entry among its candidates).
inline void mask_clear_equal(const std::int64_t* index, std::int64_t value, std::size_t n,
                             std::uint8_t* mask) noexcept {
#if defined(SPMHD_COMPRESS_AVX512)
    const __m512i v = _mm512_set1_epi64(value);
    std::size_t g = 0;
    for (; 8 * g + 8 <= n; ++g)
        mask[g] = static_cast<std::uint8_t>(mask[g] & ~_mm512_cmpeq_epi64_mask(_mm512_loadu_si512(index + 8 * g), v));
    if (8 * g < n) {
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - 8 * g)) - 1u);
        mask[g] = static_cast<std::uint8_t>(
            mask[g] & ~_mm512_mask_cmpeq_epi64_mask(tail, _mm512_maskz_loadu_epi64(tail, index + 8 * g), v));
    }
#else
    for (std::size_t j = 0; j < n; ++j)
        if (index[j] == value) mask[j / 8] = static_cast<std::uint8_t>(mask[j / 8] & ~(1u << (j % 8)));
#endif
}

/// out[j] = min(255, a[j] scale) truncated to a byte, j < n, for a[j] scale >= 0 (e.g. the tags q8 = floor(256 r^2 /
/// (R h)^2) of a gather list).  Vectorised with a masked tail: a plain loop's vector body (64 bytes at a time, from
/// GCC) is longer than a particle's list, which then takes the scalar remainder.
inline void truncate_to_bytes(const double* a, double scale, std::size_t n, std::uint8_t* out) noexcept {
#if defined(SPMHD_COMPRESS_AVX512)
    // (the zero-masking forms throughout: GCC 12 warns about the undefined sources of the plain ones)
    const __m512d s = _mm512_set1_pd(scale), top = _mm512_set1_pd(255);
    auto quantise = [&](__m512d x) {  // 8 lanes: int32 of min(255, x scale)
        return _mm512_maskz_cvttpd_epi32(0xFF, _mm512_maskz_min_pd(0xFF, _mm512_mul_pd(x, s), top));
    };
    std::size_t j = 0;
    for (; j + 8 <= n; j += 8)
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + j),
                         _mm256_maskz_cvtepi32_epi8(0xFF, quantise(_mm512_loadu_pd(a + j))));
    if (j < n) {
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - j)) - 1u);
        _mm256_mask_cvtepi32_storeu_epi8(out + j, tail, quantise(_mm512_maskz_loadu_pd(tail, a + j)));
    }
#else
    for (std::size_t j = 0; j < n; ++j) out[j] = static_cast<std::uint8_t>(a[j] * scale < 255 ? a[j] * scale : 255);
#endif
}

/// Number of set bits of the mask of n elements.
inline std::size_t mask_count(const std::uint8_t* mask, std::size_t n) noexcept {
    std::size_t c = 0;
    for (std::size_t g = 0; g < mask_bytes(n); ++g) c += static_cast<std::size_t>(std::popcount(unsigned(mask[g])));
    return c;
}

/// The compaction of an index column and `Columns` columns of doubles by one mask: index_out[0 .. k) and
/// out[c][0 .. k) hold the index[j] and in[c][j] whose mask bit j is set, in increasing j; returns k.  The indices
/// are kept as 64-bit or narrowed to 32-bit (IndexOut std::uint32_t: the caller has checked that they fit).  One
/// pass: each group of 8 elements finds its kept count once, and the columns' compactions, independent of each
/// other, overlap.  Reads no element at or past n; writes up to compress_slack elements past k.
template <std::size_t Columns, class IndexOut>
std::size_t compress_columns(const std::int64_t* index, const std::array<const double*, Columns>& in, std::size_t n,
                             const std::uint8_t* mask, IndexOut* index_out,
                             const std::array<double*, Columns>& out) noexcept {
    static_assert(std::is_same_v<IndexOut, std::int64_t> || std::is_same_v<IndexOut, std::uint32_t>,
                  "spmhd::simd::compress_columns: indices are kept as std::int64_t or std::uint32_t");
    std::size_t kept = 0;
#if defined(SPMHD_COMPRESS_AVX512)
    auto store_index = [&](__mmask8 k, __m512i v) {
        const __m512i packed = _mm512_maskz_compress_epi64(k, v);
        if constexpr (std::is_same_v<IndexOut, std::int64_t>) _mm512_storeu_si512(index_out + kept, packed);
        else  // (the zero-masking form: GCC 12 warns about the undefined source of the plain one)
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(index_out + kept), _mm512_maskz_cvtepi64_epi32(0xFF, packed));
    };
    std::size_t g = 0;
    for (; 8 * g + 8 <= n; ++g) {
        const __mmask8 k = mask[g];
        if (k == 0) continue;  // runs of rejected elements (the candidates come in spatial order): no stores
        store_index(k, _mm512_loadu_si512(index + 8 * g));
        for (std::size_t c = 0; c < Columns; ++c)
            _mm512_storeu_pd(out[c] + kept, _mm512_maskz_compress_pd(k, _mm512_loadu_pd(in[c] + 8 * g)));
        kept += static_cast<std::size_t>(std::popcount(unsigned(k)));
    }
    if (8 * g < n) {
        const __mmask8 tail = static_cast<__mmask8>((1u << (n - 8 * g)) - 1u), k = mask[g] & tail;
        store_index(k, _mm512_maskz_loadu_epi64(tail, index + 8 * g));
        for (std::size_t c = 0; c < Columns; ++c)
            _mm512_storeu_pd(out[c] + kept, _mm512_maskz_compress_pd(k, _mm512_maskz_loadu_pd(tail, in[c] + 8 * g)));
        kept += static_cast<std::size_t>(std::popcount(unsigned(k)));
    }
#else
    for (std::size_t j = 0; j < n; ++j) {  // branch-free: write always, advance when kept
        index_out[kept] = static_cast<IndexOut>(index[j]);
        for (std::size_t c = 0; c < Columns; ++c) out[c][kept] = in[c][j];
        kept += (mask[j / 8] >> (j % 8)) & 1u;
    }
#endif
    return kept;
}

namespace detail {
/// Whether any of the half periods is finite (a direction in which a separation may take its minimum image).
template <std::size_t D>
bool any_finite(const std::array<double, D>& half_L) noexcept {
    for (double h : half_L)
        if (std::isfinite(h)) return true;
    return false;
}

/// compress_within (ToBox false: distance to the point `centre`, separations and r2 written) and compress_within_box
/// (ToBox true: distance to the box centre +- half, r2_out and d_out unused); Image: whether any direction takes the
/// minimum image (without, none does and the image's compares are left out).
template <bool ToBox, bool Image, int Dim, std::size_t Columns>
std::size_t compress_by_distance_imaged(const std::array<const double*, Dim>& x, const std::array<double, Dim>& centre,
                                        const std::array<double, Dim>& half, const std::array<double, Dim>& L,
                                        const std::array<double, Dim>& half_L, double bound, const std::int64_t* index,
                                        const std::array<const double*, Columns>& in, std::size_t n,
                                        std::int64_t* index_out, double* r2_out, const std::array<double*, Dim>& d_out,
                                        const std::array<double*, Columns>& out) noexcept {
    constexpr std::size_t D = static_cast<std::size_t>(Dim);
    std::size_t kept = 0;
#if defined(SPMHD_COMPRESS_AVX512)
    const __m512d b = _mm512_set1_pd(bound), zero = _mm512_setzero_pd();
    __m512d ck[D], wk[D], Lk[D], hk[D], nhk[D];
    for (std::size_t k = 0; k < D; ++k) {
        ck[k] = _mm512_set1_pd(centre[k]);
        wk[k] = _mm512_set1_pd(half[k]);
        Lk[k] = _mm512_set1_pd(L[k]);
        hk[k] = _mm512_set1_pd(half_L[k]);
        nhk[k] = _mm512_set1_pd(-half_L[k]);
    }
    // (one loop, the last block masked: with a lambda for the block, called twice, the density phase took 17% longer)
    for (std::size_t j = 0; j < n; j += 8) {  // blocks of 8: separations, test, then the compaction of what passes
        const __mmask8 lanes = j + 8 <= n ? __mmask8(0xFF) : static_cast<__mmask8>((1u << (n - j)) - 1u);
        __m512d d[D];
        __m512d r2 = zero;
        for (std::size_t k = 0; k < D; ++k) {
            __m512d dk = _mm512_sub_pd(ck[k], _mm512_maskz_loadu_pd(lanes, x[k] + j));
            if constexpr (Image) {  // (without: no direction's half period is finite, and these change nothing)
                const __mmask8 above = _mm512_cmp_pd_mask(dk, hk[k], _CMP_GT_OQ);
                const __mmask8 below = _mm512_cmp_pd_mask(dk, nhk[k], _CMP_LT_OQ);
                dk = _mm512_mask_sub_pd(dk, above, dk, Lk[k]);
                dk = _mm512_mask_add_pd(dk, below, dk, Lk[k]);
            }
            if constexpr (ToBox)  // the gap (the zero-masking form: GCC 12 warns of the plain one's undefined source)
                dk = _mm512_maskz_max_pd(0xFF, zero, _mm512_sub_pd(_mm512_abs_pd(dk), wk[k]));
            d[k] = dk;
            r2 = _mm512_fmadd_pd(dk, dk, r2);
        }
        const __mmask8 keep = _mm512_mask_cmp_pd_mask(lanes, r2, b, _CMP_LT_OQ);
        if (keep == 0) continue;  // runs of far points (the candidates come in spatial order): no stores
        _mm512_storeu_si512(index_out + kept,
                            _mm512_maskz_compress_epi64(keep, _mm512_maskz_loadu_epi64(lanes, index + j)));
        if constexpr (!ToBox) {
            _mm512_storeu_pd(r2_out + kept, _mm512_maskz_compress_pd(keep, r2));
            for (std::size_t k = 0; k < D; ++k) _mm512_storeu_pd(d_out[k] + kept, _mm512_maskz_compress_pd(keep, d[k]));
        }
        for (std::size_t c = 0; c < Columns; ++c)
            _mm512_storeu_pd(out[c] + kept, _mm512_maskz_compress_pd(keep, _mm512_maskz_loadu_pd(lanes, in[c] + j)));
        kept += static_cast<std::size_t>(std::popcount(unsigned(keep)));
    }
#else
    for (std::size_t j = 0; j < n; ++j) {  // branch-free: write always, advance when kept
        double r2 = 0;
        for (std::size_t k = 0; k < D; ++k) {
            double dk = centre[k] - x[k][j];
            dk = dk > half_L[k] ? dk - L[k] : (dk < -half_L[k] ? dk + L[k] : dk);
            if constexpr (ToBox) dk = std::max(0.0, std::abs(dk) - half[k]);
            else d_out[k][kept] = dk;
            r2 = add_square(r2, dk);
        }
        index_out[kept] = index[j];
        if constexpr (!ToBox) r2_out[kept] = r2;
        for (std::size_t c = 0; c < Columns; ++c) out[c][kept] = in[c][j];
        kept += r2 < bound ? 1u : 0u;
    }
#endif
    return kept;
}

/// compress_by_distance_imaged with Image where any direction's half period is finite.
template <bool ToBox, int Dim, std::size_t Columns>
std::size_t compress_by_distance(const std::array<const double*, Dim>& x, const std::array<double, Dim>& centre,
                                 const std::array<double, Dim>& half, const std::array<double, Dim>& L,
                                 const std::array<double, Dim>& half_L, double bound, const std::int64_t* index,
                                 const std::array<const double*, Columns>& in, std::size_t n, std::int64_t* index_out,
                                 double* r2_out, const std::array<double*, Dim>& d_out,
                                 const std::array<double*, Columns>& out) noexcept {
    if (any_finite(half_L))
        return compress_by_distance_imaged<ToBox, true, Dim>(x, centre, half, L, half_L, bound, index, in, n,
                                                             index_out, r2_out, d_out, out);
    return compress_by_distance_imaged<ToBox, false, Dim>(x, centre, half, L, half_L, bound, index, in, n, index_out,
                                                          r2_out, d_out, out);
}
}  // namespace detail

/// The compaction by distance to a point p of the n points x[k][j] (k < Dim): those with r2_j = |d_j|^2 < bound, where
/// d_j = p - x_j takes the minimum image in direction k as minimum_image_select does (d -= L[k] where d > half_L[k],
/// d += L[k] where d < -half_L[k]; half_L[k] infinite: no image), written contiguously in increasing j: their index,
/// r2 and d, and the `Columns` columns in[c]; returns their number.  One pass over the points: the separations are
/// computed and compacted in registers, 8 at a time, not first stored for all n; r2 sums the squares in order of k
/// as add_square does (bitwise the same as a scalar search's).  Reads no element at or past n; writes up to
/// compress_slack elements past the count.
template <int Dim, std::size_t Columns>
std::size_t compress_within(const std::array<const double*, Dim>& x, const std::array<double, Dim>& p,
                            const std::array<double, Dim>& L, const std::array<double, Dim>& half_L, double bound,
                            const std::int64_t* index, const std::array<const double*, Columns>& in, std::size_t n,
                            std::int64_t* index_out, double* r2_out, const std::array<double*, Dim>& d_out,
                            const std::array<double*, Columns>& out) noexcept {
    return detail::compress_by_distance<false, Dim>(x, p, std::array<double, Dim>{}, L, half_L, bound, index, in, n,
                                                    index_out, r2_out, d_out, out);
}

/// As compress_within, for the distance to the box centre +- half: the points whose gaps g_k = max(0, |d_k| - half_k)
/// (d as there, with the minimum image) have sum_k g_k^2 < bound, written as their index and the columns in[c] (the
/// positions among them, when wanted).
template <int Dim, std::size_t Columns>
std::size_t compress_within_box(const std::array<const double*, Dim>& x, const std::array<double, Dim>& centre,
                                const std::array<double, Dim>& half, const std::array<double, Dim>& L,
                                const std::array<double, Dim>& half_L, double bound, const std::int64_t* index,
                                const std::array<const double*, Columns>& in, std::size_t n, std::int64_t* index_out,
                                const std::array<double*, Columns>& out) noexcept {
    return detail::compress_by_distance<true, Dim>(x, centre, half, L, half_L, bound, index, in, n, index_out, nullptr,
                                                   std::array<double*, Dim>{}, out);
}

}  // namespace spmhd::simd
