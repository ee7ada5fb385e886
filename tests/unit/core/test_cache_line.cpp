// SPDX-License-Identifier: MIT
// CacheLinePadded: per-thread objects in an array never share a cache line (no false sharing between threads).
#include <catch2/catch.hpp>

#include <spmhd/core/cache_line.hpp>

#include <cstdint>
#include <vector>

TEST_CASE("CacheLinePadded: neighbouring elements of an array lie on different cache lines", "[core][cache_line]") {
    using Padded = spmhd::CacheLinePadded<std::vector<int>>;
    STATIC_REQUIRE(alignof(Padded) == spmhd::cache_line_bytes);
    STATIC_REQUIRE(sizeof(Padded) % spmhd::cache_line_bytes == 0);
    std::vector<Padded> per_thread(4);
    for (std::size_t t = 0; t < per_thread.size(); ++t) {
        const auto at = reinterpret_cast<std::uintptr_t>(&per_thread[t].value);
        REQUIRE(at % spmhd::cache_line_bytes == 0);  // heap arrays honour the over-alignment (C++17 aligned new)
        if (t > 0) {
            const auto before = reinterpret_cast<std::uintptr_t>(&per_thread[t - 1].value) + sizeof(std::vector<int>) - 1;
            REQUIRE(before / spmhd::cache_line_bytes < at / spmhd::cache_line_bytes);
        }
        per_thread[t].value.push_back(int(t));
    }
    REQUIRE(per_thread[3].value.front() == 3);
}
