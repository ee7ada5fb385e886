// SPDX-License-Identifier: MIT
// One scratch array of bytes per calling thread, shared by the passes of a step that each need a large array only
// while they run (the density pass's slot-ordered masses and velocities, the extra pairs while they are sorted into
// their list, the force loop's neighbour records, a reordering's permutation): the passes run one after the other, so
// sharing the memory makes the peak their largest need instead of their sum.  Each call begins the lifetime of the
// arrays it returns (of trivial types: nothing runs), which ends that of the arrays that any earlier call returned.
#pragma once

#include "spmhd/core/cache_line.hpp"
#include "spmhd/core/uninitialised.hpp"

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

namespace spmhd::detail {

/// The calling thread's scratch storage (grown by step_scratch_bytes, never shrunk).
inline uninitialised_vector<std::byte>& step_scratch_storage() {
    static thread_local uninitialised_vector<std::byte> kept;
    return kept;
}

/// The calling thread's scratch, at least `bytes` long from a cache line on (bytes beyond the old size unwritten).
inline std::byte* step_scratch_bytes(std::size_t bytes) {
    auto& kept = step_scratch_storage();
    if (kept.size() < bytes + cache_line_bytes) kept.resize(bytes + cache_line_bytes);  // room to start on a line
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(kept.data());
    return kept.data() + (cache_line_bytes - start % cache_line_bytes) % cache_line_bytes;
}

template <class T>
inline constexpr bool scratch_type = std::is_trivially_default_constructible_v<T> &&
                                     std::is_trivially_destructible_v<T> && cache_line_bytes % alignof(T) == 0;

/// How many T the calling thread's scratch holds as it is, without growing.
template <class T>
std::size_t step_scratch_room() noexcept {
    const std::size_t size = step_scratch_storage().size();
    return size > cache_line_bytes ? (size - cache_line_bytes) / sizeof(T) : 0;
}

/// An array of `size` T (unwritten) in the calling thread's step scratch, starting on a cache line; valid until the
/// next call from the same thread.  A pass takes it once, outside its parallel regions, and hands the pointer to its
/// threads (inside a parallel region every thread would see its own, empty one).
template <class T>
T* step_scratch(std::size_t size) {
    static_assert(scratch_type<T>, "spmhd::detail::step_scratch: a trivial type aligned within a cache line");
    return ::new (static_cast<void*>(step_scratch_bytes(size * sizeof(T)))) T[size];
}

/// Two arrays in the calling thread's step scratch, `size_a` A and then `size_b` B, each starting on a cache line.
template <class A, class B>
std::pair<A*, B*> step_scratch(std::size_t size_a, std::size_t size_b) {
    static_assert(scratch_type<A> && scratch_type<B>,
                  "spmhd::detail::step_scratch: trivial types aligned within a cache line");
    const std::size_t b_at = (size_a * sizeof(A) + cache_line_bytes - 1) / cache_line_bytes * cache_line_bytes;
    std::byte* const p = step_scratch_bytes(b_at + size_b * sizeof(B));
    A* const a = ::new (static_cast<void*>(p)) A[size_a];
    return {a, ::new (static_cast<void*>(p + b_at)) B[size_b]};
}

}  // namespace spmhd::detail
