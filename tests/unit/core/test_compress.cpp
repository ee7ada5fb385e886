// SPDX-License-Identifier: MIT
// Stream compaction (core/compress.hpp): the kept elements, in order, for every length and mask, compared with the
// scalar reference; nothing read at or past n.  This test is compiled with -march=native where the compiler accepts
// it (tests/CMakeLists.txt), so on an AVX-512 machine it checks the vector path against the scalar one.
#include <catch2/catch.hpp>

#include <spmhd/core/compress.hpp>

#include <array>
#include <cstdint>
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

TEST_CASE("compress keeps the selected elements in order for doubles and indices", "[core][compress]") {
    std::mt19937_64 rng(11);
    for (std::size_t n : {0u, 1u, 5u, 8u, 13u, 16u, 17u, 64u, 333u})
        for (double p : {0.0, 0.2, 0.5, 0.9, 1.0}) {
            const auto flags = keep_flags(n, p, rng);
            std::vector<std::uint8_t> mask(simd::mask_bytes(n), 0);
            for (std::size_t j = 0; j < n; ++j) mask[j / 8] |= static_cast<std::uint8_t>(flags[j] << (j % 8));
            std::vector<double> x(n);
            std::vector<std::int64_t> idx(n);
            for (std::size_t j = 0; j < n; ++j) {
                x[j] = 0.5 + double(j);
                idx[j] = std::int64_t(3 * j + 1);
            }
            std::vector<double> want_x;
            std::vector<std::int64_t> want_i;
            for (std::size_t j = 0; j < n; ++j)
                if (flags[j]) { want_x.push_back(x[j]); want_i.push_back(idx[j]); }

            std::vector<double> out_x(n + simd::compress_slack);
            std::vector<std::int64_t> out_i(n + simd::compress_slack);
            std::vector<std::uint32_t> out_u(n + simd::compress_slack);
            const std::size_t kx = simd::compress(x.data(), n, mask.data(), out_x.data());
            const std::size_t ki = simd::compress(idx.data(), n, mask.data(), out_i.data());
            const std::size_t ku = simd::compress(idx.data(), n, mask.data(), out_u.data());
            REQUIRE(kx == want_x.size());
            REQUIRE(ki == want_i.size());
            REQUIRE(ku == want_i.size());
            for (std::size_t k = 0; k < kx; ++k) {
                REQUIRE(out_x[k] == want_x[k]);
                REQUIRE(out_i[k] == want_i[k]);
                REQUIRE(out_u[k] == std::uint32_t(want_i[k]));
            }
            std::vector<double> ref(n + simd::compress_slack);  // the scalar reference gives the same
            REQUIRE(simd::detail::compress_scalar(x.data(), n, mask.data(), ref.data()) == kx);
            for (std::size_t k = 0; k < kx; ++k) REQUIRE(ref[k] == out_x[k]);
        }
}

TEST_CASE("compress_columns keeps the same elements as compress applied to each column", "[core][compress]") {
    std::mt19937_64 rng(13);
    constexpr std::size_t columns = 3;
    for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 24u, 31u, 200u})
        for (double p : {0.0, 0.3, 0.7, 1.0}) {
            const auto flags = keep_flags(n, p, rng);
            std::vector<std::uint8_t> mask(simd::mask_bytes(n), 0);
            for (std::size_t j = 0; j < n; ++j) mask[j / 8] |= static_cast<std::uint8_t>(flags[j] << (j % 8));
            std::vector<std::int64_t> idx(n);
            std::vector<std::vector<double>> col(columns, std::vector<double>(n));
            for (std::size_t j = 0; j < n; ++j) {
                idx[j] = std::int64_t(5 * j + 2);
                for (std::size_t c = 0; c < columns; ++c) col[c][j] = double(c) + 0.25 * double(j);
            }
            // outputs appended after 3 elements already there, with a sentinel after the room of n + slack
            const std::size_t offset = 3, room = offset + n + simd::compress_slack;
            const double sentinel = -7.0;
            std::vector<std::int64_t> out_i(room + 1, -1);
            std::vector<std::vector<double>> out(columns, std::vector<double>(room + 1, sentinel));
            std::array<const double*, columns> in_p;
            std::array<double*, columns> out_p;
            for (std::size_t c = 0; c < columns; ++c) {
                in_p[c] = col[c].data();
                out_p[c] = out[c].data() + offset;
            }
            const std::size_t kept =
                simd::compress_columns(idx.data(), in_p, n, mask.data(), out_i.data() + offset, out_p);
            std::vector<std::int64_t> want_i(n + simd::compress_slack);
            REQUIRE(kept == simd::compress(idx.data(), n, mask.data(), want_i.data()));
            for (std::size_t k = 0; k < kept; ++k) REQUIRE(out_i[offset + k] == want_i[k]);
            for (std::size_t c = 0; c < columns; ++c) {
                std::vector<double> want(n + simd::compress_slack);
                REQUIRE(simd::compress(col[c].data(), n, mask.data(), want.data()) == kept);
                for (std::size_t k = 0; k < kept; ++k) REQUIRE(out[c][offset + k] == want[k]);
                for (std::size_t k = 0; k < offset; ++k) REQUIRE(out[c][k] == sentinel);  // nothing before
                REQUIRE(out[c][room] == sentinel);                                          // nor past the room
            }
            REQUIRE(out_i[room] == -1);
        }
}
