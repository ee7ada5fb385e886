// SPDX-License-Identifier: MIT
// Test helper: bitwise equality of two arrays of doubles, for the tests whose results must be identical.
#pragma once

#include <cstddef>
#include <cstring>

namespace spmhd::test {

/// x and y have the same size and the same bits (NaN-safe; -0 != +0).
template <class A>
bool same_bits(const A& x, const A& y) {
    return x.size() == y.size() &&  // (an empty array's data() may be null, which memcmp must not get)
           (x.size() == 0 || std::memcmp(x.data(), y.data(), sizeof(double) * std::size_t(x.size())) == 0);
}

}  // namespace spmhd::test
