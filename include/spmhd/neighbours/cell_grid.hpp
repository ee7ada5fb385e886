// SPDX-License-Identifier: MIT
// CellGrid: a uniform cell list over the box (periodic or open per direction) for candidate neighbours, one particle
// at a time: the simple search of neighbours::build_gather and the benchmarks' baseline (the density pass uses Tree).
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace spmhd::neighbours {

/// Particles binned into cubic cells of side >= `cell_size` by a counting sort (O(N)), in raster order of the cells
/// and, within a cell, in increasing particle index.  A per-particle cell list: each query is one particle's sphere
/// (neighbours::build_gather, and the grid baseline of bench_neighbours); hydro::compute_density and System search
/// with neighbours::Tree, which groups particles into leaves.
/// `for_each_candidate(x, radius, f)` visits every particle in the cells that a sphere of `radius`
/// around x touches, each exactly once (periodic cell indices wrap; a direction with fewer cells than
/// the sphere spans is visited once in full).  Candidates are visited in a fixed order, cell by cell,
/// so every sum built from them is deterministic.  Periodic directions use ghost-free wrapping: the
/// caller applies Box::minimum_image to separations, which is valid while radius <= L/2.
template <int Dim, class Real = double>
class CellGrid {
public:
    static constexpr int max_reach = 4;  ///< cells per direction beyond which the sphere test is skipped
    using Positions = Eigen::Array<Real, Eigen::Dynamic, Dim>;

    void build(const Box<Dim, Real>& box, const Positions& x, Real cell_size) {
        const index_t n = x.rows();
        periodic_ = box.periodic;
        index_t total = 1;
        const Real max_cells_per_dim = std::max<Real>(1, std::ceil(std::pow(Real(4 * std::max<index_t>(n, 1)), Real(1) / Dim)));
        for (int k = 0; k < Dim; ++k) {
            Real lo = box.lo[k], hi = box.hi[k];
            if (!periodic_[k] && n > 0) {  // open: grid over the particles' extent
                lo = x.col(k).minCoeff();
                hi = x.col(k).maxCoeff();
                if (!(hi > lo)) hi = lo + cell_size;
            }
            const Real L = hi - lo;
            int nk = static_cast<int>(std::floor(L / std::max(cell_size, std::numeric_limits<Real>::min())));
            nk = std::clamp(nk, 1, static_cast<int>(max_cells_per_dim));
            n_[k] = nk;
            origin_[k] = lo;
            width_[k] = L / nk;
            total *= nk;
        }
        start_.assign(static_cast<std::size_t>(total + 1), 0);
        cell_of_.resize(static_cast<std::size_t>(n));
        for (index_t i = 0; i < n; ++i) {
            const index_t c = cell_index(x, i);
            cell_of_[static_cast<std::size_t>(i)] = c;
            ++start_[static_cast<std::size_t>(c + 1)];
        }
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        index_.resize(static_cast<std::size_t>(n));
        fill_.assign(start_.begin(), start_.end() - 1);
        for (index_t i = 0; i < n; ++i) index_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)])]++)] = i;
    }

    /// Call f(b) for every candidate b within the cells touched by the sphere (x, radius).
    template <class F>
    void for_each_candidate(const Vec<Dim, Real>& xa, Real radius, F&& f) const {
        visit_cells(xa, radius, [&](index_t cell) {
            const auto s = start_[static_cast<std::size_t>(cell)], e = start_[static_cast<std::size_t>(cell + 1)];
            for (auto j = s; j < e; ++j) f(index_[static_cast<std::size_t>(j)]);
        });
    }

private:
    /// Call f(cell) for every cell that the sphere (x, radius) touches, in raster order of the offsets from the lowest
    /// one; cells wrap in periodic directions, and a direction whose cells the sphere all spans is visited once in full.
    template <class F>
    void visit_cells(const Vec<Dim, Real>& x, Real radius, F&& f) const {
        std::array<int, Dim> first{}, count{};
        std::array<bool, Dim> full{};
        for (int k = 0; k < Dim; ++k) {
            const int c0 = cell_floor(k, x[k] - radius), c1 = cell_floor(k, x[k] + radius);
            if (periodic_[k]) {
                if (c1 - c0 + 1 >= n_[k]) { first[k] = 0; count[k] = n_[k]; full[static_cast<std::size_t>(k)] = true; }
                else { first[k] = c0; count[k] = c1 - c0 + 1; }
            } else {
                const int a = std::clamp(c0, 0, n_[k] - 1), b = std::clamp(c1, 0, n_[k] - 1);
                first[k] = a; count[k] = b - a + 1;
            }
        }
        // per-direction squared gap between x and each visited cell column (0 where x lies in it), so that cells
        // entirely beyond `radius` are skipped
        std::array<std::array<Real, 2 * max_reach + 2>, Dim> gap2{};
        bool prune = true;
        for (int k = 0; k < Dim; ++k) {
            if (count[k] > 2 * max_reach + 2) { prune = false; break; }
            for (int o = 0; o < count[k]; ++o) {
                const Real cell_lo = origin_[k] + Real(first[k] + o) * width_[k];  // unwrapped image of the cell
                const Real cell_hi = cell_lo + width_[k];
                const Real g = x[k] < cell_lo ? cell_lo - x[k] : (x[k] > cell_hi ? x[k] - cell_hi : Real(0));
                gap2[static_cast<std::size_t>(k)][static_cast<std::size_t>(o)] = full[static_cast<std::size_t>(k)] ? Real(0) : g * g;
            }
        }
        const Real r2 = radius * radius;
        std::array<int, Dim> off{};
        while (true) {
            Real d2 = 0;
            if (prune)
                for (int k = 0; k < Dim; ++k) d2 += gap2[static_cast<std::size_t>(k)][static_cast<std::size_t>(off[k])];
            if (d2 <= r2) {
                index_t cell = 0;
                for (int k = Dim - 1; k >= 0; --k) {
                    int ck = first[k] + off[k];
                    if (ck < 0) ck += n_[k];
                    else if (ck >= n_[k]) ck -= n_[k];
                    cell = cell * n_[k] + ck;
                }
                f(cell);
            }
            int k = 0;
            while (k < Dim && ++off[k] == count[k]) { off[k] = 0; ++k; }
            if (k == Dim) break;
        }
    }

    /// floor((x - origin)/width) in direction k, unclamped (may lie outside [0, n)), saturated to a safe int range.
    int cell_floor(int k, Real xk) const noexcept {
        const Real c = std::floor((xk - origin_[k]) / width_[k]);
        return static_cast<int>(std::clamp(c, Real(-4 * n_[k] - 4), Real(5 * n_[k] + 4)));
    }
    int clamp_cell(int k, Real xk) const noexcept {
        const int c = static_cast<int>(std::floor((xk - origin_[k]) / width_[k]));
        return std::clamp(c, 0, n_[k] - 1);
    }
    index_t cell_index(const Positions& x, index_t i) const noexcept {
        index_t c = 0;
        for (int k = Dim - 1; k >= 0; --k) c = c * n_[k] + clamp_cell(k, x(i, k));
        return c;
    }

    std::array<int, Dim> n_{};
    std::array<Real, Dim> origin_{}, width_{};
    std::array<bool, Dim> periodic_{};
    std::vector<index_t> start_, index_, cell_of_, fill_;
};

}  // namespace spmhd::neighbours
