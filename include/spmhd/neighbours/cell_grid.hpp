// SPDX-License-Identifier: MIT
// CellGrid: a uniform cell list over the box (periodic or open per direction) for candidate neighbours.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <limits>
#include <vector>

namespace spmhd::neighbours {

/// Particles binned into cubic cells of side >= `cell_size` by a counting sort (O(N)); the cells are numbered
/// along a Morton curve and the positions copied in that order (sorted_x), so that a cell's particles, and
/// neighbouring cells, are contiguous in memory for the pair loops that read them.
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
            length_[k] = L;
            total *= nk;
        }
        number_cells_along_morton_curve(total);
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
        for (int k = 0; k < Dim; ++k) {  // positions in cell order: a cell's particles are contiguous
            auto& xk = sorted_x_[static_cast<std::size_t>(k)];
            xk.resize(static_cast<std::size_t>(n));
            for (std::size_t j = 0; j < xk.size(); ++j) xk[j] = x(index_[j], k);
        }
    }

    /// Call f(first, last, shift, full) for every cell within `radius` of the box [lo, hi] (a point: lo = hi), as
    /// the range [first, last) of slots in cell order (particle index_of(j), position sorted_x(k)[j]).  The periodic
    /// image of the cell that the query touches lies at sorted_x + shift, so r_ab = (x_a - x_b) - shift, bitwise
    /// what Box::minimum_image gives.  In a direction where the query covers the whole periodic box (full[k]: fewer
    /// cells than it spans) every cell is visited once with shift 0, and the caller takes the minimum image.
    template <class F>
    void for_each_cell(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real radius, F&& f) const {
        visit_cells(lo, hi, radius, [&](index_t cell, const std::array<Real, Dim>& shift, const std::array<bool, Dim>& full) {
            f(static_cast<std::size_t>(start_[static_cast<std::size_t>(cell)]),
              static_cast<std::size_t>(start_[static_cast<std::size_t>(cell + 1)]), shift, full);
        });
    }

    /// Slot j (cell order) holds particle index_of(j).
    index_t index_of(std::size_t j) const noexcept { return index_[j]; }
    /// Coordinate k of the particles in cell order.
    const Real* sorted_x(int k) const noexcept { return sorted_x_[static_cast<std::size_t>(k)].data(); }

    /// Call f(b) for every candidate b within the cells touched by the sphere (x, radius).
    template <class F>
    void for_each_candidate(const Vec<Dim, Real>& xa, Real radius, F&& f) const {
        visit_cells(xa, xa, radius, [&](index_t cell, const std::array<Real, Dim>&, const std::array<bool, Dim>&) {
            const auto s = start_[static_cast<std::size_t>(cell)], e = start_[static_cast<std::size_t>(cell + 1)];
            for (auto j = s; j < e; ++j) f(index_[static_cast<std::size_t>(j)]);
        });
    }

    /// Call f(cell, shift, full) for every cell within `radius` of the box [lo, hi]; see for_each_cell.
    template <class F>
    void visit_cells(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real radius, F&& f) const {
        std::array<int, Dim> first{}, count{};
        std::array<bool, Dim> full{};
        for (int k = 0; k < Dim; ++k) {
            const int c0 = cell_floor(k, lo[k] - radius), c1 = cell_floor(k, hi[k] + radius);
            if (periodic_[k]) {
                if (c1 - c0 + 1 >= n_[k]) { first[k] = 0; count[k] = n_[k]; full[static_cast<std::size_t>(k)] = true; }
                else { first[k] = c0; count[k] = c1 - c0 + 1; }
            } else {
                const int a = std::clamp(c0, 0, n_[k] - 1), b = std::clamp(c1, 0, n_[k] - 1);
                first[k] = a; count[k] = b - a + 1;
            }
        }
        // per-direction squared gap between the box and each visited cell column (0 where they overlap), so that
        // cells entirely beyond `radius` are skipped
        std::array<std::array<Real, 2 * max_reach + 2>, Dim> gap2{};
        bool prune = true;
        for (int k = 0; k < Dim; ++k) {
            if (count[k] > 2 * max_reach + 2) { prune = false; break; }
            for (int o = 0; o < count[k]; ++o) {
                const Real cell_lo = origin_[k] + Real(first[k] + o) * width_[k];  // unwrapped image of the cell
                const Real cell_hi = cell_lo + width_[k];
                const Real g = hi[k] < cell_lo ? cell_lo - hi[k] : (lo[k] > cell_hi ? lo[k] - cell_hi : Real(0));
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
                std::array<Real, Dim> shift{};
                for (int k = Dim - 1; k >= 0; --k) {
                    int ck = first[k] + off[k];
                    if (ck < 0) { ck += n_[k]; shift[static_cast<std::size_t>(k)] = -length_[k]; }
                    else if (ck >= n_[k]) { ck -= n_[k]; shift[static_cast<std::size_t>(k)] = length_[k]; }
                    cell = cell * n_[k] + ck;
                }
                f(rank_[static_cast<std::size_t>(cell)], shift, full);
            }
            int k = 0;
            while (k < Dim && ++off[k] == count[k]) { off[k] = 0; ++k; }
            if (k == Dim) break;
        }
    }

    int cells(int k) const noexcept { return n_[k]; }
    /// Number of cells; cell c holds the slots [cell_begin(c), cell_end(c)) in cell order.
    index_t cell_count() const noexcept { return static_cast<index_t>(start_.size()) - 1; }
    std::size_t cell_begin(index_t c) const noexcept { return static_cast<std::size_t>(start_[static_cast<std::size_t>(c)]); }
    std::size_t cell_end(index_t c) const noexcept { return static_cast<std::size_t>(start_[static_cast<std::size_t>(c) + 1]); }

private:
    /// floor((x - origin)/width) in direction k, unclamped (may lie outside [0, n)), saturated to a safe int range.
    int cell_floor(int k, Real xk) const noexcept {
        const Real c = std::floor((xk - origin_[k]) / width_[k]);
        return static_cast<int>(std::clamp(c, Real(-4 * n_[k] - 4), Real(5 * n_[k] + 4)));
    }
    int clamp_cell(int k, Real xk) const noexcept {
        const int c = static_cast<int>(std::floor((xk - origin_[k]) / width_[k]));
        return std::clamp(c, 0, n_[k] - 1);
    }
    /// Number the cells along a Morton (Z-order) curve: rank_[raster index] = position on the curve, so that cells
    /// close in space are close in memory (the slots, and the order in which the density pass visits the cells).
    void number_cells_along_morton_curve(index_t total) {
        if (static_cast<index_t>(rank_.size()) == total && ranked_for_ == n_) return;  // the same cells as last time
        ranked_for_ = n_;
        auto spread = [](std::uint64_t v) {  // bit i of v -> bit Dim i
            std::uint64_t r = 0;
            for (int bit = 0; bit < 21; ++bit) r |= ((v >> bit) & 1u) << (Dim * bit);
            return r;
        };
        std::vector<std::pair<std::uint64_t, index_t>> keys(static_cast<std::size_t>(total));
        for (index_t c = 0; c < total; ++c) {
            index_t rest = c;
            std::uint64_t key = 0;
            for (int k = 0; k < Dim; ++k) {  // raster index = ((i_{d-1} n_{d-2} + ...) n_0 + i_0)
                key |= spread(static_cast<std::uint64_t>(rest % n_[k])) << k;
                rest /= n_[k];
            }
            keys[static_cast<std::size_t>(c)] = {key, c};
        }
        std::sort(keys.begin(), keys.end());
        rank_.resize(static_cast<std::size_t>(total));
        for (index_t r = 0; r < total; ++r) rank_[static_cast<std::size_t>(keys[static_cast<std::size_t>(r)].second)] = r;
    }
    index_t cell_index(const Positions& x, index_t i) const noexcept {
        index_t c = 0;
        for (int k = Dim - 1; k >= 0; --k) c = c * n_[k] + clamp_cell(k, x(i, k));
        c = rank_[static_cast<std::size_t>(c)];
        return c;
    }

    std::array<int, Dim> n_{};
    std::array<Real, Dim> origin_{}, width_{}, length_{};
    std::array<std::vector<Real>, Dim> sorted_x_;
    std::vector<index_t> fill_;
    std::array<bool, Dim> periodic_{};
    std::vector<index_t> start_, index_, cell_of_, rank_;
    std::array<int, Dim> ranked_for_{};
};

}  // namespace spmhd::neighbours
