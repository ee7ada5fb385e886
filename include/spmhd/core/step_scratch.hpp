// SPDX-License-Identifier: MIT
// One scratch array of numbers per calling thread, shared by the passes of a step that each need a large array only
// while they run (the density pass's slot-ordered masses and velocities, the force loop's neighbour records): the
// passes run one after the other, so sharing the memory makes the peak their largest need instead of their sum.
#pragma once

#include "spmhd/core/cache_line.hpp"
#include "spmhd/core/uninitialised.hpp"

#include <cstddef>
#include <cstdint>

namespace spmhd::detail {

/// The calling thread's step scratch, resized to at least `size` elements (new elements unwritten) and starting on a
/// cache line; valid until the next call from the same thread.  A pass takes it once, outside its parallel regions,
/// and hands the pointer to its threads (inside a parallel region every thread would see its own, empty one).
template <class Real>
Real* step_scratch(std::size_t size) {
    static thread_local uninitialised_vector<Real> kept;
    constexpr std::size_t line = cache_line_bytes / sizeof(Real);  // room to start on the next line
    if (kept.size() < size + line) kept.resize(size + line);
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(kept.data());
    return kept.data() + (cache_line_bytes - start % cache_line_bytes) % cache_line_bytes / sizeof(Real);
}

}  // namespace spmhd::detail
