// SPDX-License-Identifier: MIT
// CacheLineAllocator and step_scratch: arrays start on a cache line whatever their size and element type, through
// growth and copies, and keep their contents as a std::vector does.
#include <catch2/catch.hpp>

#include <spmhd/core/aligned_allocator.hpp>
#include <spmhd/core/step_scratch.hpp>

#include <cstdint>
#include <numeric>

namespace {
template <class T>
bool on_line(const T* p) {
    return reinterpret_cast<std::uintptr_t>(p) % spmhd::cache_line_bytes == 0;
}
}  // namespace

TEST_CASE("line_aligned_vector: data() starts on a cache line through growth", "[core][aligned_allocator]") {
    spmhd::line_aligned_vector<double> d;
    spmhd::line_aligned_vector<std::uint8_t> bytes;
    spmhd::line_aligned_vector<std::uint32_t> index;
    for (std::size_t n : {1u, 3u, 17u, 100u, 4097u, 100000u}) {
        d.resize(n);
        bytes.resize(n);
        index.resize(n);
        REQUIRE(on_line(d.data()));
        REQUIRE(on_line(bytes.data()));
        REQUIRE(on_line(index.data()));
    }
    std::iota(d.begin(), d.end(), 0.5);
    d.shrink_to_fit();
    const spmhd::line_aligned_vector<double> copy = d;
    REQUIRE(on_line(copy.data()));
    REQUIRE(copy.size() == 100000u);
    REQUIRE(copy[99999] == 99999.5);
    d.push_back(-1.0);  // growth keeps the contents
    REQUIRE(on_line(d.data()));
    REQUIRE(d[12345] == 12345.5);
    REQUIRE(d.back() == -1.0);
}

TEST_CASE("step_scratch: the pointer starts on a cache line and the array keeps the room asked for",
          "[core][aligned_allocator]") {
    for (std::size_t n : {1u, 5u, 64u, 1000u, 123457u}) {
        double* p = spmhd::detail::step_scratch<double>(n);
        REQUIRE(on_line(p));
        for (std::size_t i = 0; i < n; ++i) p[i] = double(i);  // every element asked for is writable (ASan checks)
        REQUIRE(p[n - 1] == double(n - 1));
        float* q = spmhd::detail::step_scratch<float>(n);
        REQUIRE(on_line(q));
        q[n - 1] = 1.0f;
    }
}

TEST_CASE("step_scratch: two arrays of different types, each on a cache line, one after the other",
          "[core][aligned_allocator]") {
    for (std::size_t n : {1u, 5u, 64u, 1000u, 123457u}) {
        const auto [a, b] = spmhd::detail::step_scratch<std::uint32_t, double>(n, n + 3);
        REQUIRE(on_line(a));
        REQUIRE(on_line(b));
        REQUIRE(reinterpret_cast<const char*>(b) >= reinterpret_cast<const char*>(a + n));  // no overlap
        for (std::size_t i = 0; i < n; ++i) a[i] = std::uint32_t(i);
        for (std::size_t i = 0; i < n + 3; ++i) b[i] = -double(i);
        REQUIRE(a[n - 1] == std::uint32_t(n - 1));
        REQUIRE(b[n + 2] == -double(n + 2));
        // the room now held, in either type, covers what was asked
        REQUIRE(spmhd::detail::step_scratch_room<double>() >= n / 2 + n + 3);
    }
}
