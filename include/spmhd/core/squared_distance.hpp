// SPDX-License-Identifier: MIT
// One step of a squared distance summed over the directions, computed the same way by every neighbour search.
#pragma once

#include <cmath>

namespace spmhd {

/// r2 + dk^2: the step of r^2 = sum_k d_k^2 summed over the directions in order from r2 = 0, as one fused
/// multiply-add where the target has one (as the vectorised searches compute it, simd::compress_within), so that the
/// r^2 of a pair is bitwise the same in every search (the density pass's gather test and extra_pairs' completion of
/// it) whatever the compiler's contraction setting (-ffp-contract).
template <class Real>
inline Real add_square(Real r2, Real dk) noexcept {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
    return std::fma(dk, dk, r2);
#else
    return r2 + dk * dk;
#endif
}

}  // namespace spmhd
