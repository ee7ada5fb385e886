// SPDX-License-Identifier: MIT
// One scratch array of numbers per calling thread, shared by the passes of a step that each need a large array only
// while they run (the density pass's slot-ordered masses and velocities, the force loop's neighbour records): the
// passes run one after the other, so sharing the memory makes the peak their largest need instead of their sum.
#pragma once

#include "spmhd/core/uninitialised.hpp"

#include <cstddef>

namespace spmhd::detail {

/// The calling thread's step scratch, resized to at least `size` elements (new elements unwritten); valid until the
/// next call from the same thread.  A pass takes it once, outside its parallel regions, and hands the pointer to its
/// threads (inside a parallel region every thread would see its own, empty one).
template <class Real>
Real* step_scratch(std::size_t size) {
    static thread_local uninitialised_vector<Real> kept;
    if (kept.size() < size) kept.resize(size);
    return kept.data();
}

}  // namespace spmhd::detail
