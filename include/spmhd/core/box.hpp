// SPDX-License-Identifier: MIT
// Box: the computational domain, open or periodic in each direction, and the minimum-image convention.
#pragma once

#include "spmhd/core/types.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace spmhd {

/// The minimum image of one separation component written as selects, for the vectorised pair loops: L the period
/// and half_L = L/2, or infinity where no image is taken (Box::image_periods), so that there is no branch
/// (Box::minimum_image_component calls it too).  Scalars, not a struct of the periods: GCC 12 does not vectorise the
/// force loop when it reads them from one.
template <class Real>
constexpr Real minimum_image_select(Real dk, Real L, Real half_L) noexcept {
    return dk > half_L ? dk - L : (dk < -half_L ? dk + L : dk);
}

/// An axis-aligned domain [lo, hi].  In a periodic direction positions are wrapped into [lo, hi) and
/// separations use the minimum image; in an open direction the bounds only bracket the particles.
template <int Dim, class Real = double>
struct Box {
    Vec<Dim, Real> lo = Vec<Dim, Real>::Zero();
    Vec<Dim, Real> hi = Vec<Dim, Real>::Ones();
    std::array<bool, Dim> periodic{};

    static Box open(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) { return Box{lo, hi, {}}; }
    static Box fully_periodic(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) {
        Box b{lo, hi, {}};
        b.periodic.fill(true);
        return b;
    }

    Real length(int k) const noexcept { return hi[k] - lo[k]; }
    bool any_periodic() const noexcept {
        for (bool p : periodic) if (p) return true;
        return false;
    }

    /// Replace r_ab by its nearest periodic image (exactly antisymmetric: image(-d) == -image(d)).
    void minimum_image(Vec<Dim, Real>& d) const noexcept {
        for (int k = 0; k < Dim; ++k) minimum_image_component(k, d[k]);
    }

    /// The minimum image of one component d_k of a separation (unchanged in an open direction).
    void minimum_image_component(int k, Real& dk) const noexcept {
        if (periodic[k]) dk = minimum_image_select(dk, length(k), Real(0.5) * length(k));
    }

    /// For minimum_image_select: per direction k the period L[k] and half_L[k] = L[k]/2, or infinity where
    /// image[k] is not set (normally image = periodic).
    void image_periods(Real (&L)[Dim], Real (&half_L)[Dim], const std::array<bool, Dim>& image) const noexcept {
        for (int k = 0; k < Dim; ++k) {
            L[k] = length(k);
            half_L[k] = image[static_cast<std::size_t>(k)] ? Real(0.5) * L[k] : std::numeric_limits<Real>::infinity();
        }
    }
    void image_periods(Real (&L)[Dim], Real (&half_L)[Dim]) const noexcept { image_periods(L, half_L, periodic); }

    /// Wrap a coordinate in a periodic direction into [lo, hi).
    Real wrap(int k, Real xk) const noexcept {
        if (!periodic[k]) return xk;
        const Real L = length(k);
        if (xk >= lo[k] && xk < hi[k]) return xk;
        Real y = xk - L * std::floor((xk - lo[k]) / L);
        if (y >= hi[k]) y -= L;  // guard against round-off landing on hi
        return y;
    }

    /// Throws std::invalid_argument unless lo < hi in every direction.
    void validate() const {
        for (int k = 0; k < Dim; ++k)
            if (!(hi[k] > lo[k]) || !std::isfinite(lo[k]) || !std::isfinite(hi[k]))
                throw std::invalid_argument("spmhd::Box: need finite lo < hi in direction " + std::to_string(k) +
                                            " (lo = " + std::to_string(lo[k]) + ", hi = " + std::to_string(hi[k]) + ")");
    }
};

}  // namespace spmhd
