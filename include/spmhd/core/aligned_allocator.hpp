// SPDX-License-Identifier: MIT
// An allocator that starts every block on a cache line, so that a vectorised loop from element 0 of an array loads
// whole 64-byte lines (an AVX-512 load that straddles two lines costs about two; malloc gives 16-byte alignment).
#pragma once

#include "spmhd/core/cache_line.hpp"

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace spmhd {

/// std::allocator<T>, except that each block starts on a cache line (cache_line_bytes).
template <class T>
struct CacheLineAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind { using other = CacheLineAllocator<U>; };
    CacheLineAllocator() noexcept = default;
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(cache_line_bytes)));
    }
    void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(cache_line_bytes)); }
};
template <class T, class U>
bool operator==(const CacheLineAllocator<T>&, const CacheLineAllocator<U>&) noexcept { return true; }

/// A std::vector whose data() starts on a cache line.
template <class T>
using line_aligned_vector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace spmhd
