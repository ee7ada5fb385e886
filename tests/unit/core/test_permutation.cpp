// SPDX-License-Identifier: MIT
// first_not_in_permutation: the first entry outside the range or repeated, for signed indices from 0 and unsigned
// ids from 1.
#include <catch2/catch.hpp>

#include <spmhd/core/permutation.hpp>

#include <cstdint>
#include <vector>

TEST_CASE("first_not_in_permutation finds the first entry out of range or repeated", "[core]") {
    const std::vector<std::int64_t> shuffled{3, 0, 4, 1, 2};
    CHECK(spmhd::first_not_in_permutation(shuffled.data(), shuffled.size(), std::int64_t(0)) == 5);
    const std::vector<std::int64_t> repeated{3, 0, 4, 0, 2};
    CHECK(spmhd::first_not_in_permutation(repeated.data(), repeated.size(), std::int64_t(0)) == 3);
    const std::vector<std::int64_t> negative{3, -1, 4, 1, 2};
    CHECK(spmhd::first_not_in_permutation(negative.data(), negative.size(), std::int64_t(0)) == 1);
    const std::vector<std::int64_t> beyond{3, 0, 5, 1, 2};
    CHECK(spmhd::first_not_in_permutation(beyond.data(), beyond.size(), std::int64_t(0)) == 2);

    const std::vector<std::uint64_t> ids{2, 1, 3};  // from 1, as particle ids
    CHECK(spmhd::first_not_in_permutation(ids.data(), ids.size(), std::uint64_t(1)) == 3);
    const std::vector<std::uint64_t> zero{2, 0, 3};
    CHECK(spmhd::first_not_in_permutation(zero.data(), zero.size(), std::uint64_t(1)) == 1);
    const std::vector<std::uint64_t> big{2, 1, 4};
    CHECK(spmhd::first_not_in_permutation(big.data(), big.size(), std::uint64_t(1)) == 2);
    CHECK(spmhd::first_not_in_permutation(ids.data(), 0, std::uint64_t(1)) == 0);  // empty: a permutation
}
