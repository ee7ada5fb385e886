// SPDX-License-Identifier: MIT
// Per-thread objects on cache lines of their own, so that threads updating their own object (e.g. a buffer's size)
// do not invalidate each other's cache lines (false sharing).
#pragma once

#include <cstddef>

namespace spmhd {

/// The cache-line size assumed for padding (x86-64 and most AArch64 cores).
inline constexpr std::size_t cache_line_bytes = 64;

/// A T alone on its cache line(s): an array of these gives each thread's T its own lines.
template <class T>
struct alignas(cache_line_bytes) CacheLinePadded {
    T value{};
};

}  // namespace spmhd
