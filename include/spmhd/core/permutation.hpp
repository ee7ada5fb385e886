// SPDX-License-Identifier: MIT
// Whether a list of integers is a permutation (each of first .. first + n - 1 exactly once), e.g. particle ids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace spmhd {

/// The position of the first entry of v[0 .. n) that lies outside first .. first + n - 1 or repeats an earlier one;
/// n when v is a permutation of first .. first + n - 1.
template <class Int>
std::size_t first_not_in_permutation(const Int* v, std::size_t n, Int first) {
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        if (v[i] < first || static_cast<std::uint64_t>(v[i] - first) >= n) return i;
        const auto k = static_cast<std::size_t>(v[i] - first);
        if (seen[k]) return i;
        seen[k] = true;
    }
    return n;
}

}  // namespace spmhd
