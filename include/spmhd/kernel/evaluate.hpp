// SPDX-License-Identifier: MIT
// Dimensional kernel values W(r,h), dW/dr, dW/dh and the search radius, built from a Kernel's shape.
#pragma once

#include "spmhd/kernel/concepts.hpp"

namespace spmhd::kernel {

namespace detail {
/// x^N for a compile-time N >= 0, by repeated squaring (no std::pow in the pair loops).
template <int N, class T>
constexpr T ipow(T x) noexcept {
    static_assert(N >= 0, "ipow: negative exponent");
    if constexpr (N == 0) {
        return T(1);
    } else if constexpr (N % 2 == 0) {
        const T y = ipow<N / 2>(x);
        return y * y;
    } else {
        return x * ipow<N - 1>(x);
    }
}
}  // namespace detail

/// W(r, h) = sigma_d / h^d * f(r/h)   (Price 2012, JCP 231, 759, section 2).
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real w(Real r, Real h) noexcept {
    return Real(K::template sigma<Dim>) / detail::ipow<Dim>(h) * K::template f<Dim>(r / h);
}

/// Scalar dW/dr = sigma_d / h^(d+1) * f'(r/h); the gradient is grad_a W_ab = dw_dr * rhat_ab.
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real dw_dr(Real r, Real h) noexcept {
    return Real(K::template sigma<Dim>) / detail::ipow<Dim + 1>(h) * K::template df<Dim>(r / h);
}

/// W and dW/dr from 1/h (the pair loops hold 1/h, so that no division is needed per pair).
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real w_hinv(Real r, Real hinv) noexcept {
    return Real(K::template sigma<Dim>) * detail::ipow<Dim>(hinv) * K::template f<Dim>(r * hinv);
}
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real dw_dr_hinv(Real r, Real hinv) noexcept {
    return Real(K::template sigma<Dim>) * detail::ipow<Dim + 1>(hinv) * K::template df<Dim>(r * hinv);
}

/// dW/dh = -sigma_d / h^(d+1) * (d f(q) + q f'(q)), q = r/h: the grad-h term
/// Omega_a = 1 - (dh_a/drho_a) sum_b m_b dW_ab/dh_a (Springel & Hernquist 2002; Price 2012).
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real dw_dh(Real r, Real h) noexcept {
    const Real q = r / h;
    return -Real(K::template sigma<Dim>) / detail::ipow<Dim + 1>(h) *
           (Real(Dim) * K::template f<Dim>(q) + q * K::template df<Dim>(q));
}

/// Neighbour-search radius support * h: pairs with r >= radius(h) contribute nothing.
template <class K, int Dim, class Real>
requires Kernel<K, Dim, Real>
constexpr Real radius(Real h) noexcept {
    return Real(K::support) * h;
}

}  // namespace spmhd::kernel
