// SPDX-License-Identifier: MIT
// Tree: particles sorted along a Morton curve into a tree of 2^d-way (octant) splits, fewer near the leaves, whose
// leaves are the groups of the pair loops; neighbour candidates found per leaf by walking the tree.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace spmhd::neighbours {

/// A tree over the particles, built in O(N) (Morton keys sorted from the last build's order, or by radix
/// passes, then one pass that splits key ranges into 2^Dim octants, or fewer children near the leaves, see split):
/// every node holds a contiguous range of slots in Morton order and the bounding box of its particles; a leaf holds
/// at most `leaf_size` particles (more only where keys coincide at the finest level).  Between builds refresh()
/// keeps it for positions that have moved a little.
/// Queries are O(log N + candidates) whatever the density contrast, so clustered distributions cost about what
/// uniform ones do.  Periodic directions are ghost-free: node distances use the minimum image of the centres, and
/// the caller takes the minimum image of each separation (for_each_cell reports every periodic direction as
/// `full`, with shift 0), which is valid while radii stay below half the box.
/// The density pass (hydro::compute_density) uses group_count/group_begin/group_end (runs of sibling leaves), the
/// clusters of groups (cluster_count/cluster_group_begin/cluster_group_end), index_of, order, sorted_x and
/// for_each_cell.
template <int Dim, class Real = double>
class Tree {
public:
    using Positions = Eigen::Array<Real, Eigen::Dynamic, Dim>;
    static constexpr int bits = Dim == 1 ? 60 : Dim == 2 ? 30 : 20;  ///< key bits per direction

    /// The most particles in a leaf unless told: 12.  The density pass's groups (leaves, or runs of small sibling
    /// leaves) are then ~8 particles, whose candidates (within 1.005 R h_max of the group's box) each member scans once
    /// (hydro::compute_density).  Particles a flow has disordered fill a leaf's box less evenly than a lattice does:
    /// after 40 steps of the benchmark's flow at 64^3, groups of 10.6 particles from leaves of up to 16 spanned 1.5 h
    /// and gave each member 232 candidates; leaves of up to 12 give groups of 8.0 spanning 1.25 h and 185 candidates.
    static constexpr std::size_t default_leaf_size = 12;

    void build(const Box<Dim, Real>& box, const Positions& x, std::size_t leaf_size = default_leaf_size) {
        const index_t n = x.rows();
        leaf_size_ = std::max<std::size_t>(leaf_size, 1);
        for (int k = 0; k < Dim; ++k) {
            periodic_[static_cast<std::size_t>(k)] = box.periodic[k];
            length_[static_cast<std::size_t>(k)] = box.length(k);
            Real lo = box.lo[k], hi = box.hi[k];
            if (!box.periodic[k] && n > 0) {
                lo = x.col(k).minCoeff();
                hi = x.col(k).maxCoeff();
            }
            origin_[static_cast<std::size_t>(k)] = lo;
            const Real span = hi > lo ? hi - lo : Real(1);
            scale_[static_cast<std::size_t>(k)] = Real(std::uint64_t(1) << bits) / span;
        }
        // Morton keys, sorted by (key, index): deterministic, whatever order they start in
        const bool reorder = ordered_ && index_.size() == static_cast<std::size_t>(n);  // index_: the last order
        ordered_ = false;
        keys_.resize(static_cast<std::size_t>(n));
        index_.resize(static_cast<std::size_t>(n));
        auto fill_keys = [&](bool in_last_order) {
#pragma omp parallel for schedule(static)
            for (index_t i = 0; i < n; ++i) {
                const auto s = static_cast<std::size_t>(i);
                if (!in_last_order) index_[s] = i;
                keys_[s] = key(x, index_[s]);
            }
        };
        // In the last build's order the keys are nearly sorted (the particles moved a little): then a local sort
        // that sets the few far movers aside, O(N), replaces the 8 radix passes (stable, from index order)
        fill_keys(reorder);
        ordered_by_radix_ = !sort_nearly_sorted();
        if (ordered_by_radix_) {
            fill_keys(false);
            radix_sort();
        }
        ordered_ = true;
        assemble(x, 0);
    }

    /// The tree of a build whose sorted keys and slot order were `keys` and `order` (slot j: keys[j], particle
    /// order[j]; e.g. from a checkpoint, System::tree_state), for the positions `now`, with the displacement
    /// `displacement` as recorded: the same slots, leaves, groups and clusters as that build (they follow from the
    /// keys alone), with the nodes' boxes of the positions now, so that every walk still finds every particle within
    /// reach.  The keys must be sorted by (key, particle) and `order` a permutation of the particles (not checked).
    void restore(const Box<Dim, Real>& box, const std::vector<std::uint64_t>& keys, const std::vector<index_t>& order,
                 const Positions& now, Real displacement, std::size_t leaf_size = default_leaf_size) {
        leaf_size_ = std::max<std::size_t>(leaf_size, 1);
        for (int k = 0; k < Dim; ++k) {
            periodic_[static_cast<std::size_t>(k)] = box.periodic[k];
            length_[static_cast<std::size_t>(k)] = box.length(k);
        }
        keys_ = keys;
        index_ = order;
        ordered_ = true;
        ordered_by_radix_ = false;
        aside_.clear();
        assemble(now, displacement);
    }

private:
    /// The rest of a build from the sorted keys_ and index_: the positions in slot order, the nodes, the groups and
    /// the clusters.
    void assemble(const Positions& x, Real displacement) {
        const auto n = static_cast<index_t>(index_.size());
        for (int k = 0; k < Dim; ++k) {
            auto& xk = sorted_x_[static_cast<std::size_t>(k)];
            xk.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
            for (std::size_t j = 0; j < xk.size(); ++j) xk[j] = x(index_[j], k);
        }
        displacement_ = displacement;
        ++builds_;
        nodes_.clear();
        leaves_.clear();
        leaf_parent_.clear();
        group_first_.clear();
        cluster_first_.clear();
        cluster_group_first_.clear();
        if (n == 0) return;
        nodes_.push_back(Node{});
        split(0, 0, static_cast<std::size_t>(n), 0, no_parent, std::numeric_limits<std::size_t>::max());
        make_groups();
    }

public:

    /// Keep the tree (its slots, nodes, groups and clusters) for positions that moved a little since the last build:
    /// sorted_x takes the positions x in the same slot order, and displacement() grows by the largest move of a
    /// particle since the last build or refresh (minimum image), which every walk then adds to its radius, so that it
    /// still finds every particle within reach (a node's box, made at the build, lies within displacement() of where
    /// its particles are now).  Returns false where the tree must be built instead: no build yet, x of another size,
    /// or a displacement that would exceed `limit` (sorted_x is then overwritten, as the build overwrites it again).
    bool refresh(const Positions& x, Real limit) {
        const std::size_t n = index_.size();
        if (nodes_.empty() || static_cast<std::size_t>(x.rows()) != n) return false;
        Real move2 = 0;  // the largest squared move (max: exact, the same for any number of threads)
#pragma omp parallel for schedule(static) reduction(max : move2)
        for (std::size_t j = 0; j < n; ++j) {
            Real d2 = 0;
            for (int k = 0; k < Dim; ++k) {
                const auto kk = static_cast<std::size_t>(k);
                const Real xk = x(index_[j], k);
                Real d = std::abs(xk - sorted_x_[kk][j]);
                if (periodic_[kk]) d = std::min(d, length_[kk] - d);  // (positions wrapped into the box)
                d2 += d * d;
                sorted_x_[kk][j] = xk;
            }
            move2 = std::max(move2, d2);
        }
        displacement_ += std::sqrt(move2);
        return displacement_ <= limit;  // (a NaN position is not measured: System::check_state stops a run before)
    }
    /// The sorted Morton keys of the last build, in slot order (restore).
    const std::vector<std::uint64_t>& keys() const noexcept { return keys_; }
    std::size_t leaf_size() const noexcept { return leaf_size_; }
    /// The sum of the largest moves since the last build (refresh), a bound on how far any particle has moved since.
    Real displacement() const noexcept { return displacement_; }
    /// Builds so far: a record of the tree's slots (e.g. the density pass's kept cluster runs) holds while this is
    /// unchanged.
    std::uint64_t builds() const noexcept { return builds_; }

    /// Particles the last build's sort set aside as far movers along the curve (see sort_nearly_sorted; 0 after
    /// the radix passes, which a build takes when the particles are not nearly in its last order or in index order).
    std::size_t far_movers() const noexcept { return ordered_by_radix_ ? 0 : aside_.size(); }
    /// Whether the last build sorted by radix passes (the first build, or after large rearrangements).
    bool sorted_by_radix() const noexcept { return ordered_by_radix_; }

    /// Number of leaves; leaf c holds the slots [cell_begin(c), cell_end(c)), in Morton order.
    index_t cell_count() const noexcept { return static_cast<index_t>(leaves_.size()); }
    std::size_t cell_begin(index_t c) const noexcept { return nodes_[leaves_[static_cast<std::size_t>(c)]].first; }
    std::size_t cell_end(index_t c) const noexcept { return nodes_[leaves_[static_cast<std::size_t>(c)]].last; }
    /// Number of groups (the density pass's): group g holds the slots [group_begin(g), group_end(g)), one leaf or a
    /// run of sibling leaves (see make_groups), in Morton order.
    index_t group_count() const noexcept { return group_first_.empty() ? 0 : static_cast<index_t>(group_first_.size()) - 1; }
    std::size_t group_begin(index_t g) const noexcept { return group_first_[static_cast<std::size_t>(g)]; }
    std::size_t group_end(index_t g) const noexcept { return group_first_[static_cast<std::size_t>(g) + 1]; }
    /// Number of clusters: cluster k holds the groups [cluster_group_begin(k), cluster_group_end(k)), the groups of
    /// the largest subtree of at most cluster_size() particles that holds them (or of a single leaf), so that
    /// neighbour candidates found once for a cluster serve each of its groups.  Clusters partition the groups in order.
    index_t cluster_count() const noexcept {
        return cluster_group_first_.empty() ? 0 : static_cast<index_t>(cluster_group_first_.size()) - 1;
    }
    index_t cluster_group_begin(index_t k) const noexcept {
        return cluster_group_first_[static_cast<std::size_t>(k)];
    }
    index_t cluster_group_end(index_t k) const noexcept {
        return cluster_group_first_[static_cast<std::size_t>(k) + 1];
    }
    /// The most particles in a cluster of several groups: 8 leaf_size.  On a lattice aligned with the box's halvings
    /// a cluster is a 4x4x4 block of eight 2x2x2 leaves (the octants of an 8x8x8 node hold 64); where the tree splits
    /// unevenly (a disordered distribution, a lattice not aligned with the halvings) its subtrees of up to 8 leaf_size
    /// share one walk: 4 leaf_size left those on average half as large (density phase -14% once the benchmark's flow has
    /// disordered a 32^3 lattice, step -3.3% at 64^3; no change on the aligned lattice).
    std::size_t cluster_size() const noexcept { return 8 * leaf_size_; }
    /// Slot j holds particle index_of(j); order() is that permutation (particles along the Morton curve).
    index_t index_of(std::size_t j) const noexcept { return index_[j]; }
    const index_t* order() const noexcept { return index_.data(); }
    /// After the particles were permuted by order() (particle j is the one slot j held, ParticleData::permute): slot j
    /// holds particle j.  The next build then starts from that order as from the last one (nearly sorted).
    void relabel_in_order() noexcept {
        for (std::size_t j = 0; j < index_.size(); ++j) index_[j] = static_cast<index_t>(j);
    }
    /// Coordinate k of the particles in slot order.
    const Real* sorted_x(int k) const noexcept { return sorted_x_[static_cast<std::size_t>(k)].data(); }

    /// Call f(first, last, shift, full) for the slot range of every leaf whose box lies within `radius` of the box
    /// [lo, hi] (minimum image in periodic directions); shift is 0 and full[k] is true in every periodic direction
    /// (the caller takes the minimum image of each separation there).  After refresh(), within radius +
    /// displacement() of the leaves' boxes as built: every particle within `radius` of [lo, hi] is in a leaf reported.
    template <class F>
    void for_each_cell(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real radius, F&& f) const {
        if (nodes_.empty()) return;
        const std::array<Real, Dim> shift{};
        const Real reach = radius + displacement_;
        const Real r2 = reach * reach;
        std::array<Real, Dim> qc{}, qe{};
        for (int k = 0; k < Dim; ++k) {
            qc[static_cast<std::size_t>(k)] = Real(0.5) * (lo[k] + hi[k]);
            qe[static_cast<std::size_t>(k)] = Real(0.5) * (hi[k] - lo[k]);
        }
        std::size_t stack[64 * (1 << Dim)];
        std::size_t top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[stack[--top]];
            Real d2 = 0;
            for (int k = 0; k < Dim; ++k) {
                const auto kk = static_cast<std::size_t>(k);
                Real dc = std::abs(node.centre[kk] - qc[kk]);
                dc = periodic_[kk] ? std::min(dc, length_[kk] - dc) : dc;
                const Real gap = std::max(Real(0), dc - node.half[kk] - qe[kk]);
                d2 += gap * gap;
            }
            if (!(d2 < r2)) continue;
            if (node.children == 0) {
                f(node.first, node.last, shift, periodic_);
            } else {
                for (int c = node.children - 1; c >= 0; --c) stack[top++] = node.child + static_cast<std::size_t>(c);
            }
        }
    }

private:
    struct Node {
        std::size_t first = 0, last = 0;     ///< slot range
        std::size_t child = 0;               ///< index of the first child (children are contiguous)
        int children = 0;                    ///< 0 for a leaf
        std::array<Real, Dim> centre{}, half{};  ///< bounding box of the particles: centre and half-widths
    };

    void set_box(std::size_t id, const std::array<Real, Dim>& lo, const std::array<Real, Dim>& hi) {
        for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) {
            nodes_[id].centre[k] = Real(0.5) * (lo[k] + hi[k]);
            nodes_[id].half[k] = Real(0.5) * (hi[k] - lo[k]);
        }
    }

    /// The Morton key: bit b of cell coordinate d at bit Dim b + d.
    std::uint64_t key(const Positions& x, index_t i) const noexcept {
        std::uint64_t k = 0;
        constexpr std::uint64_t top = (std::uint64_t(1) << bits) - 1;
        for (int d = 0; d < Dim; ++d) {
            const Real q = (x(i, d) - origin_[static_cast<std::size_t>(d)]) * scale_[static_cast<std::size_t>(d)];
            const std::uint64_t c = q <= 0 ? 0 : q >= Real(top) ? top : static_cast<std::uint64_t>(q);
            k |= spread(c) << d;
        }
        return k;
    }

    /// The low `bits` bits of c moved to bits 0, Dim, 2 Dim, ... (shift-and-mask steps, each doubling the gaps).
    static constexpr std::uint64_t spread(std::uint64_t c) noexcept {
        if constexpr (Dim == 1) {
            return c;
        } else if constexpr (Dim == 2) {
            c &= 0x3fffffffu;
            c = (c | c << 16) & 0x0000ffff0000ffffu;
            c = (c | c << 8) & 0x00ff00ff00ff00ffu;
            c = (c | c << 4) & 0x0f0f0f0f0f0f0f0fu;
            c = (c | c << 2) & 0x3333333333333333u;
            return (c | c << 1) & 0x5555555555555555u;
        } else {
            c &= 0xfffffu;
            c = (c | c << 32) & 0x001f00000000ffffu;
            c = (c | c << 16) & 0x001f0000ff0000ffu;
            c = (c | c << 8) & 0x100f00f00f00f00fu;
            c = (c | c << 4) & 0x10c30c30c30c30c3u;
            return (c | c << 2) & 0x1249249249249249u;
        }
    }

    /// Sort (keys_, index_) by (key, index) where they are nearly in that order, in O(N): each element moves back
    /// by insertion at most `reach` places; one that belongs further back, or that later elements pushed up more
    /// than `pushes` times (it belongs further ahead), is set aside: a particle that crossed the boundary of a large
    /// cell, whose key moved far along the curve.  Those few are sorted and merged back.  Gives up (returns false,
    /// the arrays no longer a permutation) once more than N/16 are set aside.
    bool sort_nearly_sorted() {
        constexpr std::size_t reach = 16;
        constexpr std::uint8_t pushes = 8;
        const std::size_t n = keys_.size();
        auto before = [](std::uint64_t ka, index_t ia, std::uint64_t kb, index_t ib) {
            return ka < kb || (ka == kb && ia < ib);
        };
        aside_.clear();
        pushed_.resize(n);
        std::array<std::pair<std::uint64_t, index_t>, reach> moving;
        std::size_t m = 0;  // keys_[0, m): sorted, from elements [0, i)
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t k = keys_[i];
            const index_t id = index_[i];
            if (m == 0 || !before(k, id, keys_[m - 1], index_[m - 1])) {
                keys_[m] = k, index_[m] = id, pushed_[m] = 0, ++m;
                continue;
            }
            std::size_t j = m - 1;  // insert at j, within reach
            while (j > 0 && m - j < reach && before(k, id, keys_[j - 1], index_[j - 1])) --j;
            if (j > 0 && before(k, id, keys_[j - 1], index_[j - 1])) {
                aside_.emplace_back(k, id);  // belongs further back
            } else {
                const std::size_t up = m - j;
                std::array<std::uint8_t, reach> count;
                for (std::size_t r = 0; r < up; ++r) {
                    moving[r] = {keys_[j + r], index_[j + r]};
                    count[r] = static_cast<std::uint8_t>(pushed_[j + r] + 1);
                }
                keys_[j] = k, index_[j] = id, pushed_[j] = 0, m = j + 1;
                for (std::size_t r = 0; r < up; ++r) {
                    if (count[r] > pushes) aside_.push_back(moving[r]);  // belongs further ahead
                    else keys_[m] = moving[r].first, index_[m] = moving[r].second, pushed_[m] = count[r], ++m;
                }
            }
            if (16 * aside_.size() > n) return false;
        }
        std::sort(aside_.begin(), aside_.end(),
                  [&](const auto& a, const auto& b) { return before(a.first, a.second, b.first, b.second); });
        std::size_t a = m, b = aside_.size(), w = n;  // merge from the back
        while (b > 0) {
            --w;
            if (a > 0 && before(aside_[b - 1].first, aside_[b - 1].second, keys_[a - 1], index_[a - 1])) {
                --a;
                keys_[w] = keys_[a], index_[w] = index_[a];
            } else {
                --b;
                keys_[w] = aside_[b].first, index_[w] = aside_[b].second;
            }
        }
        return true;
    }

    /// LSD radix sort of (keys_, index_) by key, 8 bits a pass over the Dim * bits key bits.
    void radix_sort() {
        const std::size_t n = keys_.size();
        key_tmp_.resize(n);
        index_tmp_.resize(n);
        for (int shift = 0; shift < Dim * bits; shift += 8) {
            std::array<std::size_t, 257> count{};
            for (std::size_t i = 0; i < n; ++i) ++count[((keys_[i] >> shift) & 0xffu) + 1];
            for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t to = count[(keys_[i] >> shift) & 0xffu]++;
                key_tmp_[to] = keys_[i];
                index_tmp_[to] = index_[i];
            }
            keys_.swap(key_tmp_);
            index_.swap(index_tmp_);
        }
        // the radix passes are the exception after the first build (see build), so their scratch is not kept
        std::vector<std::uint64_t>().swap(key_tmp_);
        std::vector<index_t>().swap(index_tmp_);
    }

    /// Make node `id` over slots [first, last), whose keys share their first `depth` bits: a leaf, or the children
    /// given by the next w key bits, w <= Dim the most that leave children of at least leaf_size/2 particles on
    /// average (each bit halves the node's cell in one direction, the directions in turn; w = Dim gives the 2^Dim
    /// octants).  So leaves of a uniform distribution hold leaf_size/2 .. leaf_size particles whatever its alignment
    /// with the cells: octant splits alone leave ~leaf_size/2^Dim in each child of a node a little larger than
    /// leaf_size (e.g. ~3.8 on a 100^3 lattice).  Each child is a range of the Morton order and a box of the key grid.
    /// `parent_count` is the parent's particle count: the first node of at most cluster_size() starts a cluster.
    void split(std::size_t id, std::size_t first, std::size_t last, int depth, std::size_t parent,
               std::size_t parent_count) {
        nodes_[id].first = first;
        nodes_[id].last = last;
        if (last - first <= cluster_size() && parent_count > cluster_size()) cluster_first_.push_back(first);
        if (last - first <= leaf_size_ || depth >= Dim * bits) {
            std::array<Real, Dim> lo{}, hi{};
            lo.fill(std::numeric_limits<Real>::max());
            hi.fill(std::numeric_limits<Real>::lowest());
            for (std::size_t j = first; j < last; ++j)
                for (int k = 0; k < Dim; ++k) {
                    const auto kk = static_cast<std::size_t>(k);
                    lo[kk] = std::min(lo[kk], sorted_x_[kk][j]);
                    hi[kk] = std::max(hi[kk], sorted_x_[kk][j]);
                }
            set_box(id, lo, hi);
            leaves_.push_back(id);
            leaf_parent_.push_back(parent);
            return;
        }
        // children: the ranges of equal value of the next `width` key bits (keys are sorted, so they are contiguous)
        int width = 1;  // the most bits, up to Dim, that leave children of at least leaf_size/2 on average
        while (width < Dim && (last - first) >= (std::size_t(1) << width) * leaf_size_) ++width;
        width = std::min(width, Dim * bits - depth);
        const int shift = Dim * bits - depth - width;
        const std::uint64_t digit_mask = (std::uint64_t(1) << width) - 1;
        std::array<std::size_t, (1 << Dim) + 1> bound{};
        bound[0] = first;
        for (int digit = 1; digit <= (1 << width); ++digit) {
            const auto it = std::partition_point(keys_.begin() + static_cast<std::ptrdiff_t>(bound[static_cast<std::size_t>(digit - 1)]),
                                                 keys_.begin() + static_cast<std::ptrdiff_t>(last), [&](std::uint64_t k) {
                                                     return ((k >> shift) & digit_mask) < std::uint64_t(digit);
                                                 });
            bound[static_cast<std::size_t>(digit)] = static_cast<std::size_t>(it - keys_.begin());
        }
        int nonempty = 0;
        for (int digit = 0; digit < (1 << width); ++digit)
            nonempty += bound[static_cast<std::size_t>(digit + 1)] > bound[static_cast<std::size_t>(digit)] ? 1 : 0;
        if (nonempty == 1) {  // all in one child: descend without making a node for it
            split(id, first, last, depth + width, parent, std::min(parent_count, last - first));  // (one cluster start)
            return;
        }
        const std::size_t child = nodes_.size();
        nodes_.resize(child + static_cast<std::size_t>(nonempty));
        nodes_[id].child = child;
        nodes_[id].children = nonempty;
        std::size_t c = child;
        for (int digit = 0; digit < (1 << width); ++digit) {
            const std::size_t a = bound[static_cast<std::size_t>(digit)], b = bound[static_cast<std::size_t>(digit + 1)];
            if (b > a) split(c++, a, b, depth + width, id, last - first);
        }
        std::array<Real, Dim> lo{}, hi{};
        lo.fill(std::numeric_limits<Real>::max());
        hi.fill(std::numeric_limits<Real>::lowest());
        for (std::size_t k = child; k < child + static_cast<std::size_t>(nonempty); ++k)
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
                lo[d] = std::min(lo[d], nodes_[k].centre[d] - nodes_[k].half[d]);
                hi[d] = std::max(hi[d], nodes_[k].centre[d] + nodes_[k].half[d]);
            }
        set_box(id, lo, hi);
    }

    std::array<bool, Dim> periodic_{};
    std::array<Real, Dim> origin_{}, scale_{}, length_{};
    std::size_t leaf_size_ = default_leaf_size;
    std::vector<std::uint64_t> keys_, key_tmp_;
    std::vector<index_t> index_, index_tmp_;
    bool ordered_ = false;           ///< index_ holds the order of the last build
    bool ordered_by_radix_ = false;  ///< the last build took the radix passes
    std::vector<std::pair<std::uint64_t, index_t>> aside_;  ///< sort_nearly_sorted: elements set aside
    std::vector<std::uint8_t> pushed_;                      ///< sort_nearly_sorted: times each was pushed up
    std::array<std::vector<Real>, Dim> sorted_x_;
    Real displacement_ = 0;     ///< refresh(): the sum of the largest moves since the build
    std::uint64_t builds_ = 0;  ///< builds so far
    std::vector<Node> nodes_;
    std::vector<std::size_t> leaves_;
    std::vector<std::size_t> leaf_parent_;  ///< the node each leaf is a child of
    std::vector<std::size_t> group_first_;  ///< first slot of each group, then n
    std::vector<std::size_t> cluster_first_;  ///< first slot of each cluster (split's order: increasing)
    std::vector<index_t> cluster_group_first_;  ///< first group of each cluster, then the group count
    static constexpr std::size_t no_parent = std::numeric_limits<std::size_t>::max();

    /// Groups: runs of sibling leaves of one cluster, merged while the group has fewer than leaf_size/2 particles and
    /// stays within leaf_size (leaves of a distribution that is not uniform may hold few particles); then the first
    /// group of each cluster.
    void make_groups() {
        const std::size_t min_group = std::max<std::size_t>(leaf_size_ / 2, 1);
        std::size_t open = 0;     // particles in the group being built
        std::size_t cluster = 0;  // clusters begun so far
        for (std::size_t i = 0; i < leaves_.size(); ++i) {
            const Node& leaf = nodes_[leaves_[i]];
            const std::size_t count = leaf.last - leaf.first;
            const bool new_cluster = cluster < cluster_first_.size() && cluster_first_[cluster] == leaf.first;
            const bool join = i > 0 && !new_cluster && leaf_parent_[i] == leaf_parent_[i - 1] && open < min_group &&
                              open + count <= leaf_size_;
            if (new_cluster) {
                cluster_group_first_.push_back(static_cast<index_t>(group_first_.size()));
                ++cluster;
            }
            if (join) {
                open += count;
            } else {
                group_first_.push_back(leaf.first);
                open = count;
            }
        }
        group_first_.push_back(nodes_[0].last);
        cluster_group_first_.push_back(static_cast<index_t>(group_first_.size()) - 1);
    }
};

}  // namespace spmhd::neighbours
