// SPDX-License-Identifier: MIT
// Gather-transpose: the records (rows of fields) of the elements named by an index list, written as columns.
// A pair loop that reads its neighbours' fields from such columns loads them with unit stride instead of one hardware
// gather per field: with AVX-512 each group of 8 records is loaded 8 fields at a time and transposed in registers.
#pragma once

#include <cstddef>
#include <type_traits>
#if defined(__AVX512F__)
#include <immintrin.h>
#define SPMHD_TRANSPOSE_AVX512 1
#endif

namespace spmhd::simd {

/// Columns are written in whole groups of 8: column k is written up to index roundup8(count) - 1, the entries past
/// count repeating the last group's first record (so that a loop over whole groups computes with real values there),
/// and each record is read in blocks of up to 8 fields, i.e. up to field roundup8(fields) - 1 (into the next record,
/// so a record array ends with `transpose_slack` readable elements after its last record).
inline constexpr std::size_t transpose_slack = 8;

namespace detail {
template <class Real, class Index>
void gather_transpose_scalar(const Real* records, std::size_t stride, const Index* index, std::size_t count,
                             std::size_t fields, Real* const* columns) noexcept {
    const std::size_t padded = (count + 7) / 8 * 8, last_group = count / 8 * 8;
    for (std::size_t k = 0; k < fields; ++k) {
        for (std::size_t j = 0; j < count; ++j)
            columns[k][j] = records[static_cast<std::size_t>(index[j]) * stride + k];
        for (std::size_t j = count; j < padded; ++j)
            columns[k][j] = records[static_cast<std::size_t>(index[last_group]) * stride + k];
    }
}

#if defined(SPMHD_TRANSPOSE_AVX512)
/// In-register transpose of the 8 x 8 block r (row l = record l's 8 fields) into c (column k = field k of the 8
/// records): unpack pairs, then combine 128-bit and 256-bit halves (24 shuffles).
inline void transpose8x8(const __m512d r[8], __m512d c[8]) noexcept {
    __m512d t[8], u[8];
    const __mmask8 all = 0xFF;  // (the zero-masking forms: GCC 12 warns about the undefined source of the plain ones)
    for (int i = 0; i < 4; ++i) {
        t[2 * i] = _mm512_maskz_unpacklo_pd(all, r[2 * i], r[2 * i + 1]);      // r0[0] r1[0] r0[2] r1[2] ...
        t[2 * i + 1] = _mm512_maskz_unpackhi_pd(all, r[2 * i], r[2 * i + 1]);  // r0[1] r1[1] r0[3] r1[3] ...
    }
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    for (int i = 0; i < 2; ++i) {  // rows 4i .. 4i + 3: u = fields {0,4}, {2,6}, {1,5}, {3,7} of four records
        u[4 * i] = _mm512_permutex2var_pd(t[4 * i], lo, t[4 * i + 2]);
        u[4 * i + 1] = _mm512_permutex2var_pd(t[4 * i], hi, t[4 * i + 2]);
        u[4 * i + 2] = _mm512_permutex2var_pd(t[4 * i + 1], lo, t[4 * i + 3]);
        u[4 * i + 3] = _mm512_permutex2var_pd(t[4 * i + 1], hi, t[4 * i + 3]);
    }
    // the low and the high 256-bit halves of two vectors
    const __m512i low = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0), high = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
    constexpr int field[4] = {0, 2, 1, 3};  // u[i] holds fields field[i] and field[i] + 4
    for (int i = 0; i < 4; ++i) {
        c[field[i]] = _mm512_permutex2var_pd(u[i], low, u[i + 4]);
        c[field[i] + 4] = _mm512_permutex2var_pd(u[i], high, u[i + 4]);
    }
}

/// The 8 x 4 block of 4 fields of records 0 .. 7, given as z[i] = (record i's 4 fields, record i + 4's), into c
/// (column k = field k of the 8 records): unpack pairs, then gather each column's halves (8 shuffles).
inline void transpose8x4(const __m512d z[4], __m512d c[4]) noexcept {
    __m512d t[4];
    const __mmask8 all = 0xFF;  // (zero-masking forms, as above)
    for (int i = 0; i < 2; ++i) {
        t[2 * i] = _mm512_maskz_unpacklo_pd(all, z[2 * i], z[2 * i + 1]);      // r0[0] r1[0] r0[2] r1[2] r4[0] ...
        t[2 * i + 1] = _mm512_maskz_unpackhi_pd(all, z[2 * i], z[2 * i + 1]);  // r0[1] r1[1] r0[3] r1[3] r4[1] ...
    }
    const __m512i even = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), odd = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    c[0] = _mm512_permutex2var_pd(t[0], even, t[2]);
    c[2] = _mm512_permutex2var_pd(t[0], odd, t[2]);
    c[1] = _mm512_permutex2var_pd(t[1], even, t[3]);
    c[3] = _mm512_permutex2var_pd(t[1], odd, t[3]);
}

/// gather_transpose for doubles with AVX-512: each group of 8 records loaded 8 fields at a time and transposed in
/// registers, a last block of 1 to 4 fields 4 at a time.  Fields > 0: that many fields, known to the compiler (the
/// blocks unrolled, no test per store); Fields == 0: `fields_at_run_time`.
template <std::size_t Fields, class Index>
[[gnu::always_inline]] inline void gather_transpose_avx512(const double* records, std::size_t stride, const Index* index,
                                                           std::size_t count, std::size_t fields_at_run_time,
                                                           double* const* columns) noexcept {
    const std::size_t fields = Fields > 0 ? Fields : fields_at_run_time;
    for (std::size_t j0 = 0; j0 < count; j0 += 8) {
        const double* row[8];
        for (std::size_t l = 0; l < 8; ++l)  // a partial last group repeats its first record
            row[l] = records + static_cast<std::size_t>(index[j0 + l < count ? j0 + l : j0]) * stride;
        std::size_t k0 = 0;
        for (; k0 + 4 < fields; k0 += 8) {  // blocks of 8 fields while more than 4 remain
            __m512d r[8], c[8];
            for (std::size_t l = 0; l < 8; ++l) r[l] = _mm512_loadu_pd(row[l] + k0);
            transpose8x8(r, c);
            for (std::size_t k = 0; k < 8 && k0 + k < fields; ++k) _mm512_storeu_pd(columns[k0 + k] + j0, c[k]);
        }
        if (k0 < fields) {  // the last 1 to 4 fields
            __m512d z[4], c[4];
            for (std::size_t l = 0; l < 4; ++l)  // record l's 4 fields in the low half, record l + 4's above
                z[l] = _mm512_mask_broadcast_f64x4(_mm512_maskz_loadu_pd(0x0F, row[l] + k0), 0xF0,
                                                   _mm256_loadu_pd(row[l + 4] + k0));
            transpose8x4(z, c);
            for (std::size_t k = 0; k < 4 && k0 + k < fields; ++k) _mm512_storeu_pd(columns[k0 + k] + j0, c[k]);
        }
    }
}
#endif
}  // namespace detail

/// columns[k][j] = records[index[j] * stride + k] for j < count and k < fields (fields <= stride): the records of the
/// indexed elements, transposed.  See transpose_slack for what is read and written past the ends.
template <class Real, class Index>
void gather_transpose(const Real* records, std::size_t stride, const Index* index, std::size_t count,
                      std::size_t fields, Real* const* columns) noexcept {
#if defined(SPMHD_TRANSPOSE_AVX512)
    if constexpr (std::is_same_v<Real, double>)
        return detail::gather_transpose_avx512<0>(records, stride, index, count, fields, columns);
#endif
    detail::gather_transpose_scalar(records, stride, index, count, fields, columns);
}

/// gather_transpose with Fields > 0 fields known to the compiler: the blocks unrolled, no test per store.  (The force
/// loop's records, hydro/neighbour_record.hpp: with the MHD record's 16 fields the force phase took 0.94 of the time
/// with the count read at run time, scripts/ab-step.sh at 32^3, 64^3 and 1000:1; the step 0.95-0.96.)
template <std::size_t Fields, class Real, class Index>
void gather_transpose(const Real* records, std::size_t stride, const Index* index, std::size_t count,
                      Real* const* columns) noexcept {
    static_assert(Fields > 0, "spmhd::simd::gather_transpose<Fields>: Fields must be positive");
#if defined(SPMHD_TRANSPOSE_AVX512)
    if constexpr (std::is_same_v<Real, double>)
        return detail::gather_transpose_avx512<Fields>(records, stride, index, count, Fields, columns);
#endif
    detail::gather_transpose_scalar(records, stride, index, count, Fields, columns);
}

}  // namespace spmhd::simd
