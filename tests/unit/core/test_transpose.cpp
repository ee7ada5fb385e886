// SPDX-License-Identifier: MIT
// Gather-transpose (core/transpose.hpp): columns[k][j] = records[index[j] * stride + k] for every count, field count
// (read at run time, and compiled for it) and record stride, compared with the plain definition; the padding up to a
// whole group of 8 repeats the last group's first record; nothing written past the last group of 8 of each column or
// past the requested fields.
// Compiled with -march=native where the compiler accepts it (tests/CMakeLists.txt), so on an AVX-512 machine it
// checks the in-register transpose.
#include <catch2/catch.hpp>

#include <spmhd/core/transpose.hpp>

#include <cstdint>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

namespace {
/// `transpose` (gather_transpose with the field count read at run time, or compiled for it) of `count` random records
/// of `stride` numbers, `fields` of them, against the plain definition.
template <class Transpose>
void check_gather_transpose(std::mt19937_64& rng, std::size_t stride, std::size_t fields, std::size_t count,
                            Transpose&& transpose) {
    namespace simd = spmhd::simd;
    const std::size_t nrec = 50;
    std::vector<double> records(nrec * stride + simd::transpose_slack);
    for (std::size_t i = 0; i < records.size(); ++i) records[i] = 0.25 + double(i);
    std::uniform_int_distribution<std::uint32_t> pick(0, nrec - 1);
    std::vector<std::uint32_t> index(count);
    for (auto& i : index) i = pick(rng);
    const std::size_t padded = (count + 7) / 8 * 8, sentinel = padded + 1;
    std::vector<std::vector<double>> store(fields + 1, std::vector<double>(sentinel + 1, -1.0));
    std::vector<double*> columns(fields);
    for (std::size_t k = 0; k < fields; ++k) columns[k] = store[k].data();
    transpose(records.data(), stride, index.data(), count, fields, columns.data());
    for (std::size_t k = 0; k < fields; ++k) {
        for (std::size_t j = 0; j < count; ++j) REQUIRE(store[k][j] == records[index[j] * stride + k]);
        for (std::size_t j = count; j < padded; ++j)  // the last group's first record, repeated
            REQUIRE(store[k][j] == records[index[count / 8 * 8] * stride + k]);
        REQUIRE(store[k][sentinel] == -1.0);  // nothing past the last group of 8
    }
    for (double v : store[fields]) REQUIRE(v == -1.0);  // no column past the fields asked for
}

/// gather_transpose with the field count read at run time.
void check_gather_transpose(std::mt19937_64& rng, std::size_t stride, std::size_t fields, std::size_t count) {
    check_gather_transpose(rng, stride, fields, count, [](auto&&... args) { spmhd::simd::gather_transpose(args...); });
}

/// gather_transpose<Fields> for every Fields in the sequence, in records of 24 numbers and of just Fields.
template <std::size_t... Fields>
void check_compiled_counts(std::mt19937_64& rng, std::index_sequence<Fields...>) {
    auto one = [&](auto fields_constant) {
        constexpr std::size_t F = decltype(fields_constant)::value;
        auto compiled = [](const double* r, std::size_t s, const std::uint32_t* i, std::size_t n, std::size_t,
                           double* const* c) { spmhd::simd::gather_transpose<F>(r, s, i, n, c); };
        for (std::size_t count : {1u, 9u, 61u}) {
            check_gather_transpose(rng, 24, F, count, compiled);
            check_gather_transpose(rng, F, F, count, compiled);
        }
    };
    (one(std::integral_constant<std::size_t, Fields + 1>{}), ...);
}
}  // namespace

TEST_CASE("gather_transpose writes each indexed record as a column entry", "[core][transpose]") {
    std::mt19937_64 rng(5);
    for (std::size_t stride : {1u, 7u, 8u, 15u, 20u, 23u, 24u})
        for (std::size_t fields : {std::size_t(1), stride / 2 + 1, stride})
            for (std::size_t count : {0u, 1u, 7u, 8u, 9u, 16u, 61u}) check_gather_transpose(rng, stride, fields, count);
    // every field count up to 24, read at run time and compiled for it (as the force loop's records are), in records
    // of 24 numbers and in records of just that many
    for (std::size_t fields = 1; fields <= 24; ++fields)
        for (std::size_t count : {1u, 9u, 61u}) {
            check_gather_transpose(rng, 24, fields, count);
            check_gather_transpose(rng, fields, fields, count);
        }
    check_compiled_counts(rng, std::make_index_sequence<24>{});
}
