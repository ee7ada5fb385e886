// SPDX-License-Identifier: MIT
// Gather-transpose (core/transpose.hpp): columns[k][j] = records[index[j] * stride + k] for every count, field count
// and record stride, compared with the plain definition; the padding up to a whole group of 8 repeats the last
// group's first record; nothing written past the last group of 8 of each column or past the requested fields.
// Compiled with -march=native where the compiler accepts it (tests/CMakeLists.txt), so on an AVX-512 machine it
// checks the in-register transpose.
#include <catch2/catch.hpp>

#include <spmhd/core/transpose.hpp>

#include <cstdint>
#include <random>
#include <vector>

namespace {
/// gather_transpose of `count` random records of `stride` numbers, `fields` of them, against the plain definition.
void check_gather_transpose(std::mt19937_64& rng, std::size_t stride, std::size_t fields, std::size_t count) {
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
    simd::gather_transpose(records.data(), stride, index.data(), count, fields, columns.data());
    for (std::size_t k = 0; k < fields; ++k) {
        for (std::size_t j = 0; j < count; ++j) REQUIRE(store[k][j] == records[index[j] * stride + k]);
        for (std::size_t j = count; j < padded; ++j)  // the last group's first record, repeated
            REQUIRE(store[k][j] == records[index[count / 8 * 8] * stride + k]);
        REQUIRE(store[k][sentinel] == -1.0);  // nothing past the last group of 8
    }
    for (double v : store[fields]) REQUIRE(v == -1.0);  // no column past the fields asked for
}
}  // namespace

TEST_CASE("gather_transpose writes each indexed record as a column entry", "[core][transpose]") {
    std::mt19937_64 rng(5);
    for (std::size_t stride : {1u, 7u, 8u, 15u, 20u, 23u, 24u})
        for (std::size_t fields : {std::size_t(1), stride / 2 + 1, stride})
            for (std::size_t count : {0u, 1u, 7u, 8u, 9u, 16u, 61u}) check_gather_transpose(rng, stride, fields, count);
    // every field count up to 24 (among them those the force loop's records take, each compiled for its count), in
    // records of 24 numbers and in records of just that many
    for (std::size_t fields = 1; fields <= 24; ++fields)
        for (std::size_t count : {1u, 9u, 61u}) {
            check_gather_transpose(rng, 24, fields, count);
            check_gather_transpose(rng, fields, fields, count);
        }
}
