// SPDX-License-Identifier: MIT
// Column sums, products and maxima (core/column_sums.hpp): every total equals the scalar definition bit for bit and
// the exact sum to round-off, for any column count and length; the entries past n (here NaN) are never added; nothing
// is written past the last total; a maximum is the largest of the first n entries wherever it lies.  Compiled with
// -march=native where the compiler accepts it (tests/CMakeLists.txt), so on an AVX-512 machine it checks the vector
// path against the scalar one.
#include <catch2/catch.hpp>

#include <spmhd/core/column_sums.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

TEST_CASE("column_sums adds each column's first n entries in the scalar definition's order", "[core][column_sums]") {
    namespace simd = spmhd::simd;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t ncols : {1u, 3u, 7u, 8u, 9u, 19u, 22u})
        for (std::size_t n : {0u, 1u, 5u, 8u, 13u, 16u, 61u, 200u}) {
            const std::size_t padded = (n + 7) / 8 * 8;
            std::vector<std::vector<double>> store(ncols, std::vector<double>(padded));
            std::vector<const double*> columns(ncols);
            for (std::size_t k = 0; k < ncols; ++k) {
                for (std::size_t j = 0; j < padded; ++j) store[k][j] = j < n ? value(rng) * double(1 + j % 5) : nan;
                columns[k] = store[k].data();
            }
            std::vector<double> out(ncols + 1, -7.0), reference(ncols);
            simd::column_sums(columns.data(), ncols, n, out.data());
            simd::detail::column_sums_scalar(columns.data(), ncols, n, reference.data());
            for (std::size_t k = 0; k < ncols; ++k) {
                long double exact = 0;
                for (std::size_t j = 0; j < n; ++j) exact += store[k][j];
                REQUIRE(out[k] == reference[k]);  // the same bits as the scalar definition
                REQUIRE(std::abs(out[k] - double(exact)) <= 1e-14 * (1.0 + double(n)));
            }
            REQUIRE(out[ncols] == -7.0);
        }
}

TEST_CASE("column_products sums each product of two columns in the scalar definition's order", "[core][column_sums]") {
    namespace simd = spmhd::simd;
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t nu : {1u, 2u, 3u})
        for (std::size_t nv : {1u, 2u, 3u})
            for (std::size_t n : {0u, 1u, 5u, 8u, 13u, 16u, 61u, 200u}) {
                const std::size_t padded = (n + 7) / 8 * 8;
                auto columns = [&](std::size_t count, std::vector<std::vector<double>>& store) {
                    store.assign(count, std::vector<double>(padded));
                    std::vector<const double*> c(count);
                    for (std::size_t k = 0; k < count; ++k) {
                        for (std::size_t j = 0; j < padded; ++j) store[k][j] = j < n ? value(rng) * double(1 + j % 3) : nan;
                        c[k] = store[k].data();
                    }
                    return c;
                };
                std::vector<std::vector<double>> us, vs;
                const std::vector<const double*> u = columns(nu, us), v = columns(nv, vs);
                std::vector<double> out(nu * nv + 1, -7.0), reference(nu * nv);
                simd::column_products(u.data(), nu, v.data(), nv, n, out.data());
                simd::detail::column_products_scalar(u.data(), nu, v.data(), nv, n, reference.data());
                for (std::size_t i = 0; i < nu; ++i)
                    for (std::size_t k = 0; k < nv; ++k) {
                        long double exact = 0;
                        for (std::size_t j = 0; j < n; ++j) exact += (long double)us[i][j] * vs[k][j];
                        REQUIRE(out[i * nv + k] == reference[i * nv + k]);  // the same bits as the scalar definition
                        REQUIRE(std::abs(out[i * nv + k] - double(exact)) <= 1e-14 * (1.0 + double(n)));
                    }
                REQUIRE(out[nu * nv] == -7.0);
            }
}

TEST_CASE("column_max is the largest of a column's first n entries, 0 for none", "[core][column_sums]") {
    namespace simd = spmhd::simd;
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> value(0.0, 1.0);
    for (std::size_t n : {0u, 1u, 5u, 8u, 13u, 16u, 61u, 200u}) {
        const std::size_t padded = (n + 7) / 8 * 8;
        std::vector<double> c(padded);
        for (std::size_t j = 0; j < padded; ++j) c[j] = j < n ? value(rng) : 2.0;  // past n: larger, never taken
        double expected = 0;
        for (std::size_t j = 0; j < n; ++j) expected = std::max(expected, c[j]);
        REQUIRE(simd::column_max(c.data(), n) == expected);
        for (std::size_t at = 0; at < n; ++at) {  // the largest entry at each position in turn
            std::vector<double> d = c;
            d[at] = 1.5;
            REQUIRE(simd::column_max(d.data(), n) == 1.5);
        }
    }
    std::vector<double> zeros(8, -0.0);
    REQUIRE(simd::column_max(zeros.data(), 8) == 0.0);
    REQUIRE_FALSE(std::signbit(simd::column_max(zeros.data(), 8)));
}
