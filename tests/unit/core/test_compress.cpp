// SPDX-License-Identifier: MIT
// Stream compaction (core/compress.hpp): the kept elements, in order, for every length and keep fraction, compared
// with the elements picked one by one; nothing written before the output or past its room.  This test is compiled with -march=native where the compiler accepts
// it (tests/CMakeLists.txt), so on an AVX-512 machine it checks the vector path against the scalar one.
#include <catch2/catch.hpp>

#include <spmhd/core/compress.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {
namespace simd = spmhd::simd;

/// n elements, each kept with probability p, from a fixed seed.
std::vector<std::uint8_t> keep_flags(std::size_t n, double p, std::mt19937_64& rng) {
    std::bernoulli_distribution keep(p);
    std::vector<std::uint8_t> k(n);
    for (auto& f : k) f = keep(rng) ? 1 : 0;
    return k;
}
}  // namespace

TEST_CASE("mask_less sets bit j exactly when a[j] < bound, and no bit past n", "[core][compress]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 16u, 63u, 100u}) {
        std::vector<double> a(n);
        for (auto& x : a) x = u(rng);
        std::vector<std::uint8_t> mask(simd::mask_bytes(n) + 1, 0xff);
        simd::mask_less(a.data(), 0.5, n, mask.data());
        std::size_t expected = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const bool bit = (mask[j / 8] >> (j % 8)) & 1u;
            REQUIRE(bit == (a[j] < 0.5));
            expected += bit;
        }
        for (std::size_t j = n; j < 8 * simd::mask_bytes(n); ++j) REQUIRE(((mask[j / 8] >> (j % 8)) & 1u) == 0);
        REQUIRE(mask[simd::mask_bytes(n)] == 0xff);  // the byte after the mask is not written
        REQUIRE(simd::mask_count(mask.data(), n) == expected);
    }
}

TEST_CASE("truncate_to_bytes gives min(255, a scale) truncated, for every length, and writes nothing past n",
          "[core][compress]") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1.2);
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 16u, 63u, 100u}) {
        std::vector<double> a(n);
        for (auto& x : a) x = u(rng);
        if (n > 2) a[0] = 0, a[1] = 254.5 / 256, a[2] = 1.0;  // q = 0, 254.5 -> 254, 256 -> 255
        std::vector<std::uint8_t> out(n + 8, 0x5a);
        simd::truncate_to_bytes(a.data(), 256.0, n, out.data());
        for (std::size_t j = 0; j < n; ++j) {
            const double q = a[j] * 256.0;
            REQUIRE(out[j] == static_cast<std::uint8_t>(q < 255 ? q : 255));
        }
        if (n > 2) REQUIRE((out[0] == 0 && out[1] == 254 && out[2] == 255));
        for (std::size_t j = n; j < n + 8; ++j) REQUIRE(out[j] == 0x5a);
    }
}

TEST_CASE("mask_clear_equal clears exactly the bits of the entries equal to the value", "[core][compress]") {
    std::mt19937_64 rng(9);
    std::uniform_int_distribution<std::int64_t> pick(0, 5);
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 16u, 63u, 100u}) {
        std::vector<std::int64_t> index(n);
        for (auto& i : index) i = pick(rng);
        std::vector<std::uint8_t> mask(simd::mask_bytes(n) + 1, 0xff);
        for (std::size_t g = 0; g < simd::mask_bytes(n); ++g) mask[g] = static_cast<std::uint8_t>(rng());
        const std::vector<std::uint8_t> before = mask;
        simd::mask_clear_equal(index.data(), 3, n, mask.data());
        for (std::size_t j = 0; j < n; ++j) {
            const bool was = (before[j / 8] >> (j % 8)) & 1u, bit = (mask[j / 8] >> (j % 8)) & 1u;
            REQUIRE(bit == (was && index[j] != 3));
        }
        for (std::size_t j = n; j < 8 * simd::mask_bytes(n); ++j)  // bits past n as they were
            REQUIRE(((mask[j / 8] >> (j % 8)) & 1u) == ((before[j / 8] >> (j % 8)) & 1u));
        REQUIRE(mask[simd::mask_bytes(n)] == 0xff);  // the byte after the mask is not written
    }
}

namespace {
/// compress_columns of `columns` columns and the index column (kept as Index) against the kept elements picked one
/// by one from the flags, appended after 3 elements already there, with a sentinel after the room of n + slack.
template <class Index>
void check_compress_columns(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    constexpr std::size_t columns = 3;
    for (std::size_t n : {0u, 1u, 5u, 7u, 8u, 9u, 13u, 16u, 17u, 24u, 31u, 64u, 200u, 333u})
        for (double p : {0.0, 0.2, 0.5, 0.9, 1.0}) {
            const auto flags = keep_flags(n, p, rng);
            std::vector<std::uint8_t> mask(simd::mask_bytes(n), 0);
            for (std::size_t j = 0; j < n; ++j) mask[j / 8] |= static_cast<std::uint8_t>(flags[j] << (j % 8));
            std::vector<std::int64_t> idx(n);
            std::vector<std::vector<double>> col(columns, std::vector<double>(n));
            for (std::size_t j = 0; j < n; ++j) {
                idx[j] = std::int64_t(5 * j + 2);
                for (std::size_t c = 0; c < columns; ++c) col[c][j] = double(c) + 0.25 * double(j);
            }
            std::vector<std::size_t> want;  // the kept positions, in order
            for (std::size_t j = 0; j < n; ++j)
                if (flags[j]) want.push_back(j);

            const std::size_t offset = 3, room = offset + n + simd::compress_slack;
            const double sentinel = -7.0;
            std::vector<Index> out_i(room + 1, Index(12345));
            std::vector<std::vector<double>> out(columns, std::vector<double>(room + 1, sentinel));
            std::array<const double*, columns> in_p;
            std::array<double*, columns> out_p;
            for (std::size_t c = 0; c < columns; ++c) {
                in_p[c] = col[c].data();
                out_p[c] = out[c].data() + offset;
            }
            const std::size_t kept =
                simd::compress_columns(idx.data(), in_p, n, mask.data(), out_i.data() + offset, out_p);
            REQUIRE(kept == want.size());
            for (std::size_t k = 0; k < kept; ++k) REQUIRE(out_i[offset + k] == Index(idx[want[k]]));
            for (std::size_t k = 0; k < offset; ++k) REQUIRE(out_i[k] == Index(12345));  // nothing before
            REQUIRE(out_i[room] == Index(12345));                                        // nor past the room
            for (std::size_t c = 0; c < columns; ++c) {
                for (std::size_t k = 0; k < kept; ++k) REQUIRE(out[c][offset + k] == col[c][want[k]]);
                for (std::size_t k = 0; k < offset; ++k) REQUIRE(out[c][k] == sentinel);
                REQUIRE(out[c][room] == sentinel);
            }
        }
}
}  // namespace

TEST_CASE("compress_columns keeps the selected elements of every column in order, with 64-bit indices",
          "[core][compress]") {
    check_compress_columns<std::int64_t>(11);
}

TEST_CASE("compress_columns keeps the selected elements of every column in order, with indices narrowed to 32 bits",
          "[core][compress]") {
    check_compress_columns<std::uint32_t>(13);
}

TEST_CASE("compress_within keeps the points closer than the bound, in order, with their minimum-image separations",
          "[core][compress]") {
    // points in a periodic unit square (x) by an open direction (y), around p = (0.95, 0.5): the minimum image in x
    // brings points near x = 0 within reach; r2 is checked bitwise against the scalar sum of add_square
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::array<double, 2> p{0.95, 0.5}, L{1.0, 1.0},
        half_L{0.5, std::numeric_limits<double>::infinity()};
    const double bound = 0.3 * 0.3;
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 16u, 23u, 100u, 257u}) {
        std::vector<double> x0(n), x1(n), m(n);
        std::vector<std::int64_t> idx(n);
        for (std::size_t j = 0; j < n; ++j) {
            x0[j] = unit(rng), x1[j] = unit(rng), m[j] = 1.0 + double(j);
            idx[j] = std::int64_t(3 * j + 1);
        }
        // the expected kept points, one by one
        std::vector<std::size_t> want;
        std::vector<double> want_r2, want_d0, want_d1;
        for (std::size_t j = 0; j < n; ++j) {
            double d0 = p[0] - x0[j], d1 = p[1] - x1[j];
            d0 = d0 > 0.5 ? d0 - 1.0 : (d0 < -0.5 ? d0 + 1.0 : d0);
            const double r2 = spmhd::add_square(spmhd::add_square(0.0, d0), d1);
            if (r2 < bound) want.push_back(j), want_r2.push_back(r2), want_d0.push_back(d0), want_d1.push_back(d1);
        }
        const std::size_t room = n + simd::compress_slack;
        const double sentinel = -7.0;
        std::vector<std::int64_t> out_i(room + 1, 12345);
        std::vector<double> r2(room + 1, sentinel), d0(room + 1, sentinel), d1(room + 1, sentinel),
            mo(room + 1, sentinel);
        const std::size_t kept = simd::compress_within<2>({x0.data(), x1.data()}, p, L, half_L, bound, idx.data(),
                                                          std::array<const double*, 1>{m.data()}, n, out_i.data(),
                                                          r2.data(), {d0.data(), d1.data()},
                                                          std::array<double*, 1>{mo.data()});
        REQUIRE(kept == want.size());
        for (std::size_t k = 0; k < kept; ++k) {
            REQUIRE(out_i[k] == idx[want[k]]);
            REQUIRE(mo[k] == m[want[k]]);
            REQUIRE(r2[k] == want_r2[k]);
            REQUIRE(d0[k] == want_d0[k]);
            REQUIRE(d1[k] == want_d1[k]);
            REQUIRE(std::abs(d0[k]) <= 0.5);  // the minimum image
        }
        REQUIRE(out_i[room] == 12345);  // nothing past the room
        REQUIRE(r2[room] == sentinel);
        REQUIRE(mo[room] == sentinel);
        if (n >= 100) {  // some points are kept only through their periodic image
            bool through_image = false;
            for (std::size_t k = 0; k < kept; ++k) through_image = through_image || x0[want[k]] < 0.5;
            REQUIRE(through_image);
        }
    }
}

TEST_CASE("compress_within_box keeps the points closer than the bound to a box, in order, through periodic images",
          "[core][compress]") {
    // the box [0.8, 1.0] x [0.4, 0.6] in a square periodic in x, open in y: a point's squared distance to it is the
    // sum of its gaps max(0, |d_k| - half_k) squared, with the minimum image in x
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::array<double, 2> centre{0.9, 0.5}, half{0.1, 0.1}, L{1.0, 1.0},
        half_L{0.5, std::numeric_limits<double>::infinity()};
    const double bound = 0.15 * 0.15;
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 16u, 23u, 100u, 257u}) {
        std::vector<double> x0(n), x1(n);
        std::vector<std::int64_t> idx(n);
        for (std::size_t j = 0; j < n; ++j) x0[j] = unit(rng), x1[j] = unit(rng), idx[j] = std::int64_t(7 * j + 3);
        std::vector<std::size_t> want;
        for (std::size_t j = 0; j < n; ++j) {
            double d0 = centre[0] - x0[j];
            d0 = d0 > 0.5 ? d0 - 1.0 : (d0 < -0.5 ? d0 + 1.0 : d0);
            const double g0 = std::max(0.0, std::abs(d0) - half[0]);
            const double g1 = std::max(0.0, std::abs(centre[1] - x1[j]) - half[1]);
            if (spmhd::add_square(spmhd::add_square(0.0, g0), g1) < bound) want.push_back(j);
        }
        const std::size_t room = n + simd::compress_slack;
        const double sentinel = -7.0;
        std::vector<std::int64_t> out_i(room + 1, 12345);
        std::vector<double> o0(room + 1, sentinel), o1(room + 1, sentinel);
        const std::size_t kept = simd::compress_within_box<2>(
            {x0.data(), x1.data()}, centre, half, L, half_L, bound, idx.data(),
            std::array<const double*, 2>{x0.data(), x1.data()}, n, out_i.data(),
            std::array<double*, 2>{o0.data(), o1.data()});
        REQUIRE(kept == want.size());
        for (std::size_t k = 0; k < kept; ++k) {
            REQUIRE(out_i[k] == idx[want[k]]);
            REQUIRE(o0[k] == x0[want[k]]);  // the positions, carried as columns
            REQUIRE(o1[k] == x1[want[k]]);
        }
        REQUIRE(out_i[room] == 12345);
        REQUIRE(o0[room] == sentinel);
        if (n >= 100) {  // some points are kept only through their periodic image (x near 0, the box near 1)
            bool through_image = false;
            for (std::size_t k = 0; k < kept; ++k) through_image = through_image || x0[want[k]] < 0.2;
            REQUIRE(through_image);
        }
    }
}
