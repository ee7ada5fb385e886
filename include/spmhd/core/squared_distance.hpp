// SPDX-License-Identifier: MIT
// A multiply-add fused where the target has one, and one step of a squared distance summed over the directions by
// it, computed the same way by every neighbour search.
#pragma once

#include <cmath>

namespace spmhd {

/// s + u v as one fused multiply-add where the target has one (as the vectorised loops compute it), else a product and
/// a sum, whatever the compiler's contraction setting (-ffp-contract): so that a scalar loop and its vector twin give
/// the same bits.
template <class Real>
inline Real multiply_add(Real u, Real v, Real s) noexcept {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
    return std::fma(u, v, s);
#else
    return s + u * v;
#endif
}

/// r2 + dk^2: the step of r^2 = sum_k d_k^2 summed over the directions in order from r2 = 0, by multiply_add (as the
/// vectorised searches compute it, simd::compress_within), so that the r^2 of a pair is bitwise the same in every
/// search (the density pass's gather test and extra_pairs' completion of it).
template <class Real>
inline Real add_square(Real r2, Real dk) noexcept {
    return multiply_add(dk, dk, r2);
}

}  // namespace spmhd
