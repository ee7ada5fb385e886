// SPDX-License-Identifier: MIT
// Density and smoothing length: rho_a = sum_b m_b W(r_ab, h_a) with h_a = hfact (m_a/rho_a)^(1/d), and Omega_a.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/compiler.hpp"
#include "spmhd/core/compress.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/particles.hpp"
#include "spmhd/core/aligned_allocator.hpp"
#include "spmhd/core/step_scratch.hpp"
#include "spmhd/kernel/evaluate.hpp"
#include "spmhd/neighbours/neighbour_list.hpp"
#include "spmhd/neighbours/tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

// Clang reports every vectorisation hint it cannot honour (-Wpass-failed), e.g. in unoptimised or -O1 builds, where
// it does not vectorise at all: the hints are requests, so that warning is off for these loops.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace spmhd::hydro {

/// How the h-rho iteration went, for diagnostics and the performance benchmarks.
struct DensityStats {
    index_t max_iterations = 0;     ///< worst number of iterations of any particle
    index_t total_iterations = 0;   ///< summed over particles
    index_t neighbour_sum = 0;      ///< sum of the gather neighbour counts (r < R h_a), self excluded
    index_t split_groups = 0;       ///< groups whose members collected their own candidates (beside denser regions)
};

namespace detail {
/// The message of a failed h iteration (kept out of line: the cold path of the density loop).
template <int Dim, class Real>
std::string h_failure_message(index_t a, const Vec<Dim, Real>& xa, int iterations, bool too_wide,
                              std::size_t candidates, Real m_a, const std::array<Real, 8>& history) {
    std::ostringstream os;
    os.precision(10);
    os << "smoothing length of particle " << a << " at x = (" << xa.transpose() << ") did not converge after "
       << iterations << " iterations" << (too_wide ? " (its kernel radius exceeds half the periodic box)" : "")
       << ": " << candidates << " candidate neighbours, m = " << m_a << ", last h values:";
    for (int k = std::max(0, iterations - 8); k < iterations; ++k) os << ' ' << history[static_cast<std::size_t>(k % 8)];
    return os.str();
}

/// The candidate neighbours of a group of particles (one tree group, or one particle), copied once into contiguous
/// arrays so that every kernel sum over them is one unit-stride vectorised loop: every particle within `radius` of
/// the group's bounding box [lo, hi], with its position, mass and velocity.  In a periodic direction (`image`) each
/// pair takes the minimum image.  A member's near list (role near: keep_within) holds instead of the positions their
/// separations from the member and the scratch of its kernel passes; only the columns of its role are allocated.
/// Where every particle has the same mass (equal_masses, as most SPH set-ups have it) the mass column is not filled:
/// each compaction then copies one column fewer (the density phase ~0.97 at 64^3).
template <int Dim, class Real>
struct Candidates {
    /// A source of candidates (a cluster's, a group's or a particle's own: positions), or a member's near list.
    enum class Role { source, near };
    explicit Candidates(Role r = Role::source) noexcept : role(r) {}
    Role role;
    // (each column starts on a cache line: the kernel sums' vector loads from element 0 then never straddle two)
    line_aligned_vector<index_t> index;
    std::array<line_aligned_vector<Real>, Dim> x, v;  ///< (x: sources only)
    line_aligned_vector<Real> m;
    // near lists only:
    line_aligned_vector<Real> r2;                  ///< |r_ab|^2 to the member a (keep_within)
    std::array<line_aligned_vector<Real>, Dim> d;  ///< r_ab (keep_within)
    line_aligned_vector<Real> w;                   ///< scratch: m_b F_ab / r (kernel sums) for the member
    line_aligned_vector<std::uint8_t> mask;        ///< scratch: one bit per candidate (simd::compress_columns)
    line_aligned_vector<Real> r2_kept;  ///< scratch: the squared distances of a member's gather list (emit)
    std::vector<std::pair<std::size_t, std::size_t>> runs;  ///< scratch of collect_candidates: slot ranges
    std::array<bool, Dim> image{};
    bool equal_masses = false;  ///< every candidate's mass is `mass`, and the m column is not filled
    Real mass = 0;
    Real radius = 0;
    Vec<Dim, Real> lo, hi;
    std::size_t count = 0;

    std::size_t most = 0;  ///< the most candidates reserved since the last release_excess()

    std::size_t size() const noexcept { return count; }

    /// Make room for n candidates and the compaction's slack (a size grows to 1.25 times what it must hold: a
    /// steady state allocates nothing, and the room beyond the largest need stays a quarter of it).
    void reserve(std::size_t n) {
        n += simd::compress_slack;
        most = std::max(most, n);
        if (n <= index.size()) return;
        resize_columns(n + n / 4);
    }
    /// Give back the room beyond 1.25^2 times the most candidates reserved since the last call (down to 1.25
    /// times), e.g. what an h iteration from a poor first guess needed at set-up (at 1000:1 clustering, 10^5
    /// candidates for a particle beside the dense region), so that the steps keep only what they use (and at least
    /// 1024, some 100 KB in 3D).  These buffers are per thread: growth by doubling, with room kept for twice the
    /// most and at least 4096, took 37 bytes per particle more at 1000:1, 32^3, 2 threads (peak 1176 -> 1139).
    void release_excess() {
        const std::size_t keep = std::max<std::size_t>(most + most / 4, 1024);
        if (index.size() > keep + keep / 4) {
            resize_columns(keep);
            auto shrink = [](auto& col) { col.shrink_to_fit(); };
            shrink(index); shrink(m); shrink(r2); shrink(w); shrink(r2_kept); shrink(mask);
            for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) { shrink(x[k]); shrink(v[k]); shrink(d[k]); }
        }
        most = 0;
    }
    /// True when every particle within `reach` of xa is among the candidates.
    bool covers(const Vec<Dim, Real>& xa, Real reach) const noexcept {
        return reach <= radius && (xa.array() >= lo.array()).all() && (xa.array() <= hi.array()).all();
    }

private:
    void resize_columns(std::size_t n) {
        index.resize(n);
        m.resize(n);
        for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) v[k].resize(n);
        if (role == Role::source) {
            for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) x[k].resize(n);
            return;
        }
        r2.resize(n);
        w.resize(n);
        r2_kept.resize(n);
        mask.resize(simd::mask_bytes(n));
        for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) d[k].resize(n);
    }
};

/// The particles' mass and velocity in the tree's slot order, so that the candidates are copied from contiguous
/// memory (positions: Tree::sorted_x).  Where every particle has the same mass (bitwise), `m` is null and `mass`
/// that mass.
template <int Dim, class Real>
struct SlotFields {
    const Real* m = nullptr;
    std::array<const Real*, Dim> v{};
    Real mass = 0;

    /// Fill the columns in `scratch` (room for (1 + Dim) n elements), which they then view.
    template <int VDim>
    void fill(const neighbours::Tree<Dim, Real>& tree, const ParticleData<Dim, VDim, Real>& ps, Real* scratch) {
        const std::size_t n = static_cast<std::size_t>(ps.size());
        mass = n > 0 ? ps.m[0] : Real(0);
        Real* const mm = scratch;
        std::array<Real*, Dim> vv;
        for (std::size_t k = 0; k < Dim; ++k) vv[k] = scratch + (1 + k) * n;
        const index_t* order = tree.order();
        // every mass compared with the first one in the copy's own parallel pass (a NaN compares unequal: the
        // general path), not in a serial pass before it
        bool equal_masses = true;
#pragma omp parallel for schedule(static) reduction(&& : equal_masses)
        for (std::size_t j = 0; j < n; ++j) {
            const index_t b = order[j];
            mm[j] = ps.m[b];
            equal_masses = equal_masses && ps.m[b] == mass;
            for (int k = 0; k < Dim; ++k) vv[static_cast<std::size_t>(k)][j] = ps.v(b, k);
        }
        m = equal_masses ? nullptr : mm;
        for (std::size_t k = 0; k < Dim; ++k) v[k] = vv[k];
    }
};

/// The columns in[C] with the mass column ms put first (the compactions' column lists where the masses differ).
template <class T, std::size_t C>
std::array<T, 1 + C> mass_first(T ms, const std::array<T, C>& cols) noexcept {
    std::array<T, 1 + C> all;
    all[0] = ms;
    for (std::size_t c = 0; c < C; ++c) all[1 + c] = cols[c];
    return all;
}

/// Append to c the particles of one contiguous range of `len` (positions xs, indices, masses ms, velocities vs) whose
/// minimum image (in c.image's directions) lies within sqrt(rr) of the box (centre, half): the distance test and the
/// compaction of the particles that pass in one pass (simd::compress_within_box).  c must have room for c.count + len
/// (Candidates::reserve).  ms null: c.equal_masses, and no mass is copied.
template <int Dim, class Real>
void append_within(const Box<Dim, Real>& box, const Vec<Dim, Real>& centre, const Vec<Dim, Real>& half, Real rr,
                   std::size_t len, const std::type_identity_t<std::array<const Real*, Dim>>& xs, const index_t* index,
                   const Real* ms, const std::type_identity_t<std::array<const Real*, Dim>>& vs,
                   Candidates<Dim, Real>& c) {
    constexpr std::size_t D = static_cast<std::size_t>(Dim);
    Real L[Dim], half_L[Dim];
    box.image_periods(L, half_L, c.image);
    std::array<Real, D> ck, hk, period, half_period;
    for (std::size_t k = 0; k < D; ++k) {
        ck[k] = centre[static_cast<int>(k)], hk[k] = half[static_cast<int>(k)];
        period[k] = L[k], half_period[k] = half_L[k];
    }
    const std::size_t n = c.count;
    std::array<const Real*, 2 * D> in;  // x, v (and m first where the masses differ)
    std::array<Real*, 2 * D> out;
    for (std::size_t k = 0; k < D; ++k) {
        in[k] = xs[k];
        in[D + k] = vs[k];
        out[k] = c.x[k].data() + n;
        out[D + k] = c.v[k].data() + n;
    }
    // (two calls, not one in a lambda for both: GCC 12 then kept the compaction out of line, density phase 1.11)
    if (ms == nullptr)
        c.count = n + simd::compress_within_box<Dim>(xs, ck, hk, period, half_period, rr, index, in, len,
                                                     c.index.data() + n, out);
    else
        c.count = n + simd::compress_within_box<Dim>(xs, ck, hk, period, half_period, rr, index, mass_first(ms, in),
                                                     len, c.index.data() + n, mass_first(c.m.data() + n, out));
}

/// The periodic directions among `image` in which the query region, the box [lo, hi] widened by `radius`, reaches
/// the periodic box's boundary (within 1e-9 of its length: positions are wrapped to round-off).  Only there can a
/// separation that a query keeps, or the decision for one it does not, depend on the minimum image: elsewhere every
/// particle within reach lies less than half a period away and its nearer images lie beyond reach.  The distance
/// tests then skip the minimum image where it cannot act, with the same results.
template <int Dim, class Real>
std::array<bool, Dim> images_reached(const Box<Dim, Real>& box, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi,
                                     Real radius, std::type_identity_t<std::array<bool, Dim>> image) noexcept {
    for (int k = 0; k < Dim; ++k) {
        const Real slack = Real(1e-9) * box.length(k);
        if (lo[k] - radius >= box.lo[k] + slack && hi[k] + radius <= box.hi[k] - slack)
            image[static_cast<std::size_t>(k)] = false;
    }
    return image;
}

/// Start c as the (empty) candidates within `radius` of the box [lo, hi].
template <int Dim, class Real>
void begin_candidates(const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real radius, Candidates<Dim, Real>& c) {
    c.count = 0;
    c.lo = lo;
    c.hi = hi;
    c.radius = radius;
}

/// The slot ranges of the tree's leaves within `radius` of the box [lo, hi] (consecutive ranges joined) into runs;
/// returns the number of particles in them.
template <int Dim, class Real, class Slot>
std::size_t leaf_runs(const neighbours::Tree<Dim, Real>& tree, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi,
                      Real radius, std::vector<std::pair<Slot, Slot>>& runs) {
    runs.clear();
    std::size_t total = 0;
    tree.for_each_cell(lo, hi, radius, [&](std::size_t first, std::size_t last, const std::array<Real, Dim>&,
                                           const std::array<bool, Dim>&) {
        total += last - first;
        if (!runs.empty() && std::size_t(runs.back().second) == first) runs.back().second = Slot(last);
        else runs.emplace_back(Slot(first), Slot(last));
    });
    return total;
}

/// Fill c with the particles of `runs` (slot ranges holding `total` particles) within `radius` of the box [lo, hi]:
/// append_within for each range.  Returns false, with c empty, when total exceeds `limit` (nothing copied) or the
/// candidates found exceed `most_within` (the copying stops there: c's room stays within that and a range).
template <int Dim, class Real, class Slot>
bool candidates_from_runs(const neighbours::Tree<Dim, Real>& tree, const Box<Dim, Real>& box,
                          const SlotFields<Dim, Real>& slots, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi,
                          Real radius, const std::vector<std::pair<Slot, Slot>>& runs, std::size_t total,
                          Candidates<Dim, Real>& c, std::size_t limit,
                          std::size_t most_within = std::numeric_limits<std::size_t>::max()) {
    begin_candidates(lo, hi, radius, c);
    c.equal_masses = slots.m == nullptr, c.mass = slots.mass;
    if (total > limit) return false;
    std::array<bool, Dim> periodic{};  // (the tree's walks report every periodic direction: minimum image per pair)
    for (int k = 0; k < Dim; ++k) periodic[static_cast<std::size_t>(k)] = box.periodic[k];
    c.image = images_reached(box, lo, hi, radius, periodic);
    const bool bounded = most_within < total;  // (then room is made range by range)
    c.reserve(bounded ? most_within : total);
    const Vec<Dim, Real> centre = Real(0.5) * (lo + hi), half = Real(0.5) * (hi - lo);
    for (const auto& [run_first, run_last] : runs) {
        const auto first = std::size_t(run_first), last = std::size_t(run_last);
        if (bounded) c.reserve(c.count + (last - first));
        std::array<const Real*, Dim> xs, vs;
        for (int k = 0; k < Dim; ++k) {
            xs[static_cast<std::size_t>(k)] = tree.sorted_x(k) + first;
            vs[static_cast<std::size_t>(k)] = slots.v[static_cast<std::size_t>(k)] + first;
        }
        append_within(box, centre, half, radius * radius, last - first, xs, tree.order() + first,
                      slots.m ? slots.m + first : nullptr, vs, c);
        if (c.count > most_within) {
            c.count = 0;
            return false;
        }
    }
    return true;
}

/// Fill c with every particle within `radius` of the box [lo, hi]: the tree's leaves near the box (leaf_runs), then
/// append_within for each range.  Returns false, with c empty, when those leaves hold more than `limit` particles
/// (nothing copied) or more than `most_within` are within reach (candidates_from_runs).
template <int Dim, class Real>
bool collect_candidates(const neighbours::Tree<Dim, Real>& tree, const Box<Dim, Real>& box, const SlotFields<Dim, Real>& slots,
                        const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi, Real radius, Candidates<Dim, Real>& c,
                        std::size_t limit = std::numeric_limits<std::size_t>::max(),
                        std::size_t most_within = std::numeric_limits<std::size_t>::max()) {
    const std::size_t total = leaf_runs(tree, lo, hi, radius, c.runs);
    return candidates_from_runs(tree, box, slots, lo, hi, radius, c.runs, total, c, limit, most_within);
}

/// One cluster's leaves as last walked (KeptClusterRuns): the slot ranges within `radius` of its box, walked when the
/// tree had moved by `displacement`.
template <class Real>
struct KeptRuns {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;  ///< (32-bit slots: KeptClusterRuns::usable)
    std::size_t total = 0;  ///< particles in runs
    Real radius = -1;       ///< (< 0: not walked since the last build)
    Real displacement = 0;
};
}  // namespace detail

/// The density pass's cluster walks kept between passes while the tree is refreshed rather than rebuilt
/// (neighbours::Tree::refresh): each cluster's leaves are walked with a radius `skin` times larger than it needs, and
/// used again while every particle now within reach of the cluster's box must be in them.  With D the tree's
/// displacement (a bound on how far any particle has moved since the build), runs walked at D_w with radius r_w hold
/// every particle now within r of the cluster's box while r + 2 (D - D_w) <= r_w: the box and each particle have
/// each moved by at most D - D_w since.  The candidates are then copied from the runs with the exact radius, so the
/// pass finds the same particles as with a fresh walk (in the slots' order, which the refreshed tree keeps).
template <int Dim, class Real>
struct KeptClusterRuns {
    Real skin = Real(0.15);  ///< the walk's radius is (1 + skin) times the cluster's
    std::vector<detail::KeptRuns<Real>> clusters;
    std::uint64_t builds = 0;  ///< the tree build the runs belong to (neighbours::Tree::builds)

    /// Whether runs of 32-bit slots can hold the slots of n particles (otherwise the density pass walks anew).
    static bool usable(index_t n) noexcept { return std::uint64_t(n) < (std::uint64_t(1) << 32); }
    /// Forget the runs of an earlier build of `tree` (keeping their room).
    void prepare(const neighbours::Tree<Dim, Real>& tree) {
        const auto n = static_cast<std::size_t>(tree.cluster_count());
        if (clusters.size() < n) clusters.resize(n);
        if (builds != tree.builds())
            for (auto& c : clusters) c.radius = Real(-1);
        builds = tree.builds();
    }
};

namespace detail {
/// collect_candidates for cluster `k` from its kept runs where they still hold every particle within `radius` of
/// [lo, hi] (KeptClusterRuns), otherwise from a new walk with the skin, which is then kept.
template <int Dim, class Real>
bool collect_kept_candidates(const neighbours::Tree<Dim, Real>& tree, const Box<Dim, Real>& box,
                             const SlotFields<Dim, Real>& slots, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi,
                             Real radius, Candidates<Dim, Real>& c, std::size_t limit, std::size_t most_within,
                             KeptRuns<Real>& kept, Real skin) {
    const Real D = tree.displacement();
    if (!(kept.radius >= 0 && radius + 2 * (D - kept.displacement) <= kept.radius)) {
        kept.radius = radius * (1 + skin);
        kept.displacement = D;
        kept.total = leaf_runs(tree, lo, hi, kept.radius, kept.runs);
    }
    return candidates_from_runs(tree, box, slots, lo, hi, radius, kept.runs, kept.total, c, limit, most_within);
}

/// Fill c with the candidates of `from` within `radius` of the box [lo, hi], which lies inside from's box with
/// radius <= from.radius: the particles collect_candidates would find (the same distance test), in the same order.
template <int Dim, class Real>
void filter_candidates(const Candidates<Dim, Real>& from, const Box<Dim, Real>& box, const Vec<Dim, Real>& lo,
                       const Vec<Dim, Real>& hi, Real radius, Candidates<Dim, Real>& c) {
    begin_candidates(lo, hi, radius, c);
    c.image = images_reached(box, lo, hi, radius, from.image);
    c.equal_masses = from.equal_masses, c.mass = from.mass;
    c.reserve(from.size());
    std::array<const Real*, Dim> xs, vs;
    for (std::size_t k = 0; k < static_cast<std::size_t>(Dim); ++k) {
        xs[k] = from.x[k].data();
        vs[k] = from.v[k].data();
    }
    const Vec<Dim, Real> centre = Real(0.5) * (lo + hi), half = Real(0.5) * (hi - lo);
    append_within(box, centre, half, radius * radius, from.size(), xs, from.index.data(),
                  from.equal_masses ? nullptr : from.m.data(), vs, c);
}

/// Fill near with the candidates of `from` closer than `reach` to x_a, with their separations from x_a: index, mass
/// (unless from.equal_masses), r2 = |r_ab|^2, d = r_ab (minimum image in from's image directions) and velocity, in
/// from's order (positions are not copied).  One pass (simd::compress_within): the separations of all of from's
/// candidates are not stored.
/// reach must not exceed from's radius, and x_a must lie in from's box, so that near holds every particle within
/// reach of x_a.
template <int Dim, class Real>
void keep_within(const Box<Dim, Real>& box, const Candidates<Dim, Real>& from, const Vec<Dim, Real>& xa, Real reach,
                 Candidates<Dim, Real>& near) {
    begin_candidates(xa, xa, reach, near);
    near.image = images_reached(box, xa, xa, reach, from.image);
    near.equal_masses = from.equal_masses, near.mass = from.mass;
    near.reserve(from.size());
    constexpr std::size_t D = static_cast<std::size_t>(Dim);
    Real L[Dim], half_L[Dim];
    box.image_periods(L, half_L, near.image);
    std::array<Real, D> p, period, half_period;
    std::array<const Real*, D> x;
    std::array<Real*, D> d;
    std::array<const Real*, D> in;  // v (and m first where the masses differ)
    std::array<Real*, D> out;
    for (std::size_t k = 0; k < D; ++k) {
        p[k] = xa[static_cast<int>(k)], period[k] = L[k], half_period[k] = half_L[k];
        x[k] = from.x[k].data(), d[k] = near.d[k].data();
        in[k] = from.v[k].data(), out[k] = near.v[k].data();
    }
    if (from.equal_masses)
        near.count = simd::compress_within<Dim>(x, p, period, half_period, reach * reach, from.index.data(), in,
                                                from.size(), near.index.data(), near.r2.data(), d, out);
    else
        near.count = simd::compress_within<Dim>(x, p, period, half_period, reach * reach, from.index.data(),
                                                mass_first(from.m.data(), in), from.size(), near.index.data(),
                                                near.r2.data(), d, mass_first(near.m.data(), out));
}
}  // namespace detail

/// Solve for h_a and rho_a of every free particle (Price 2012, section 2.2.2):
///   f(h) = rho_sum(h) - rho_h(h) = 0,  rho_h = m_a (hfact/h)^d,
/// by Newton-Raphson, f'(h) = sum_b m_b dW_ab/dh + d rho_h / h, falling back to bisection whenever a Newton
/// step leaves the bracket [h_lo, h_hi] in which f changes sign.  Converged when |dh|/h < tol; then
/// rho_a = rho_h(h_a) (so h and rho are consistent) and
///   Omega_a = 1 - (dh/drho) sum_b m_b dW_ab/dh_a,  dh/drho = -h/(d rho)     (Price 2012, eq. 29).
/// Also computes, with the converged h, the velocity gradient (Price 2012, eq. 41)
///   (dv^i/dx^j)_a = -1/(Omega_a rho_a) sum_b m_b v^i_ab F_ab(h_a) rhat^j,
/// giving div v and tr(S S^T) of its traceless symmetric part.  Fixed (boundary) particles keep h, rho and Omega
/// unless `solve_fixed` (done once at set-up, so that they are in equilibrium with the free particles beside them).
///
/// `grid` is the neighbours::Tree of the current positions; its groups (single leaves or runs of sibling leaves) are
/// the groups here, and its clusters (subtrees of a few groups) the units of work of the threads.
/// Work is done per group: the candidates of all the group's particles (within 1.005 R h_max of its
/// bounding box) are collected once into contiguous arrays; each particle keeps those within 1.005 R h of itself (a
/// compaction, so that its passes do not depend on the group's shape) and iterates on its own over them, so a
/// converged particle costs nothing more.  A cluster of several groups walks the tree once, for the candidates
/// of its own bounding box, and each group takes its candidates from those (the same particles in the same order).
/// The sums are vectorised loops with the h-dependent factors taken out, W = sigma/h^d f(q) and
/// dW/dh = -sigma/h^(d+1) (d f + q f'); the self term is candidate r = 0.  A particle
/// whose kernel outgrows the group's candidates collects its own (within 1.25 R h).  Each particle's sums run in
/// the fixed candidate order, so the results do not depend on the number of threads.
/// If `gather` is given it receives the gather list |r_ab| < R h_a at the converged h (in candidate order; fixed
/// particles not re-solved use their h), so that no second tree query is needed; `assembler`, if given, records the
/// same list in its per-thread buffers (kept between calls), where it can be read as a list without copying.
/// `kept`, if given, keeps the clusters' tree walks from pass to pass while they still hold every candidate
/// (KeptClusterRuns; for a tree refreshed between builds, neighbours::Tree::refresh): the same candidates.
/// Throws PhysicsError naming the particle, its neighbour count and h history if it does not converge.
template <class K, int Dim, int VDim, class Real>
DensityStats compute_density(const Box<Dim, Real>& box, ParticleData<Dim, VDim, Real>& ps,
                             const neighbours::Tree<Dim, Real>& grid, std::type_identity_t<Real> hfact, std::type_identity_t<Real> tol, int max_iter,
                             bool solve_fixed = false, neighbours::CsrList* gather = nullptr,
                             neighbours::CsrAssembler* assembler = nullptr,
                             KeptClusterRuns<Dim, Real>* kept = nullptr) {
    constexpr Real R = Real(K::support);
    constexpr Real sigma = Real(K::template sigma<Dim>);
    const Real f0 = K::template f<Dim>(Real(0));
    const index_t n = ps.size();
    Real half_box = std::numeric_limits<Real>::max();
    for (int k = 0; k < Dim; ++k)
        if (box.periodic[k]) half_box = std::min(half_box, Real(0.5) * box.length(k));

    DensityStats stats;
    index_t first_fail = n;
    std::string fail_message;
    index_t max_it = 0, tot_it = 0, nsum = 0, split = 0;
    neighbours::CsrAssembler local_assembler;
    neighbours::CsrAssembler& assemble = assembler ? *assembler : local_assembler;
    const bool lists = gather || assembler;  // record the gather list
    if (lists) assemble.reset(n);
    const index_t nclusters = grid.cluster_count();
    if (kept && !KeptClusterRuns<Dim, Real>::usable(n)) kept = nullptr;
    if (kept) kept->prepare(grid);
    detail::SlotFields<Dim, Real> slots;  // in the calling thread's step scratch, kept between calls
    slots.fill(grid, ps, spmhd::detail::step_scratch<Real>(static_cast<std::size_t>(1 + Dim) * static_cast<std::size_t>(n)));

#pragma omp parallel reduction(max : max_it) reduction(+ : tot_it, nsum, split)
    {
        // per OS thread, kept between calls (no allocation in a steady state)
        thread_local detail::Candidates<Dim, Real> shared, group, own,
            near(detail::Candidates<Dim, Real>::Role::near);
        struct Bounds {
            Vec<Dim, Real> lo, hi;
            Real radius;  // of the candidates: margin R h_max (at most half the periodic box)
            // In a refreshed tree (neighbours::Tree::refresh) a leaf's particles can lie on both sides of a periodic
            // boundary: in each `continued` direction the box is then in coordinates continued across it from x0
            // (x0 + the minimum image of x - x0), for the cluster and its groups alike, so that each group's box
            // lies in its cluster's.  (Its members on the far side then lie outside it and collect their own.)
            std::array<bool, Dim> continued{};
            Vec<Dim, Real> x0 = Vec<Dim, Real>::Zero();
        };
        // The candidates reach margin R h: room for h to grow in the iteration without a new compaction (1.015 times
        // the kernel's volume).  The h predicted by the drift converges in one pass (1.00 iterations per particle in a
        // long run of the benchmark's flow), so a small margin is enough: 1.02 instead of 1.1 took the density phase
        // from 728 to 688 ns per particle at 64^3 (mhd_turbulence_box --tend 0.12, 1 thread), with as few
        // compactions, and 1.005 instead of 1.02 took 2-3.5% more off it (scripts/ab-step.sh, 64^3: 0.964, 0.981 and
        // 0.967; 1000:1 0.975; 32^3 0.973; an identical pair 0.999).  At 1.0 nearly every particle compacts again for
        // its gather list at the converged h (1.43).
        constexpr Real margin = Real(1.005);
        // of the particles in slots [first, last); in the frame of `outer` (its cluster's bounds) where given
        auto bounds = [&](std::size_t first, std::size_t last, const Bounds* outer) {
            Bounds b{Vec<Dim, Real>::Constant(std::numeric_limits<Real>::max()),
                     Vec<Dim, Real>::Constant(std::numeric_limits<Real>::lowest()), Real(0)};
            Real hmax = 0;
            for (std::size_t j = first; j < last; ++j) {
                for (int k = 0; k < Dim; ++k) {
                    const Real xk = grid.sorted_x(k)[j];
                    b.lo[k] = std::min(b.lo[k], xk);
                    b.hi[k] = std::max(b.hi[k], xk);
                }
                hmax = std::max(hmax, ps.h[grid.index_of(j)]);
            }
            b.radius = std::min(margin * R * hmax, half_box);
            if (outer) {
                b.continued = outer->continued, b.x0 = outer->x0;
            } else if (grid.displacement() > 0) {  // (never after a build: no leaf then spans a boundary)
                for (int k = 0; k < Dim; ++k)
                    b.continued[static_cast<std::size_t>(k)] =
                        box.periodic[k] && b.hi[k] - b.lo[k] > Real(0.5) * box.length(k);
                for (int k = 0; k < Dim; ++k) b.x0[k] = grid.sorted_x(k)[first];
            }
            for (int k = 0; k < Dim; ++k) {
                if (!b.continued[static_cast<std::size_t>(k)]) continue;
                const Real L = box.length(k), x0 = b.x0[k];
                b.lo[k] = std::numeric_limits<Real>::max(), b.hi[k] = std::numeric_limits<Real>::lowest();
                for (std::size_t j = first; j < last; ++j) {
                    Real d = grid.sorted_x(k)[j] - x0;
                    d = d > Real(0.5) * L ? d - L : d < Real(-0.5) * L ? d + L : d;
                    b.lo[k] = std::min(b.lo[k], x0 + d);
                    b.hi[k] = std::max(b.hi[k], x0 + d);
                }
            }
            return b;
        };
        // The most candidates per member that a shared query (a cluster's or a group's) may hold: 10-40 in a
        // uniform region; beyond it, beside a much denser region, the smaller queries find far fewer.
        constexpr std::size_t most_candidates_per_member = 128;
        auto process_group = [&](index_t g, const Bounds* cluster) {  // cluster: its candidates are in `shared`
            const std::size_t first = grid.group_begin(g), last = grid.group_end(g);
            if (first == last) return;
            const std::size_t limit = most_candidates_per_member * (last - first);
            // Beside a much denser region the group's box, widened by margin R h_max, takes in a large part of that
            // region (tens of thousands of candidates at 1000:1): where its leaves hold more than
            // most_candidates_per_member, each member collects its own (ensure below, within 1.25 R h_a).  A group
            // takes its candidates from its cluster's only where those are within that limit too (otherwise it
            // queries the tree itself), so that no group's candidates exceed it: a few groups beside the dense
            // region of the 1000:1 set-up took 9000 of a cluster's 12000, and the room that left in each thread's
            // buffers 38 bytes per particle at 32^3 (56 with 2 threads).
            const bool share = cluster != nullptr && shared.size() <= limit;
            const Bounds b = bounds(first, last, cluster);
            if (share) detail::filter_candidates(shared, box, b.lo, b.hi, b.radius, group);
            else if (!detail::collect_candidates(grid, box, slots, b.lo, b.hi, b.radius, group, limit))
                group.radius = Real(-1), ++split;  // covers no member

            for (std::size_t slot = first; slot < last; ++slot) {
                const index_t a = grid.index_of(slot);
                // a's position, mass and velocity from the slot-ordered copies (the same numbers), read in order
                // and just read for the candidates, not from the particles' columns in index order
                Vec<Dim, Real> xa, va;
                for (int k = 0; k < Dim; ++k) {
                    xa[k] = grid.sorted_x(k)[slot];
                    va[k] = slots.v[static_cast<std::size_t>(k)][slot];
                }
                const Real m_a = slots.m ? slots.m[slot] : slots.mass;
                // src: the candidates of a (the group's, or its own where they do not cover its kernel); near: those
                // of src closer than margin R h to x_a, over which the kernel passes run (in a long run of the
                // benchmark's flow 64 of the group's ~230 in 3D, whatever the group's shape)
                detail::Candidates<Dim, Real>* src = &group;
                near.radius = Real(-1);  // (covers nothing yet)
                auto ensure = [&](Real reach) {  // near: every particle within reach of x_a, and those a little further
                    if (!src->covers(xa, reach)) {
                        detail::collect_candidates(grid, box, slots, xa, xa, std::min(Real(1.25) * reach, half_box), own);
                        src = &own;
                    }
                    detail::keep_within(box, *src, xa, std::min(margin * reach, src->radius), near);
                };
                // the gather list at h (r2 of the candidates computed at this h); returns its length (the
                // neighbours within R h, self excluded), also when no list is recorded
                auto emit = [&](Real h) -> index_t {
                    const std::size_t nc = near.size();
                    simd::mask_less(near.r2.data(), R * h * R * h, nc, near.mask.data());
                    if (!lists) return static_cast<index_t>(simd::mask_count(near.mask.data(), nc)) - 1;  // (self: r = 0)
                    simd::mask_clear_equal(near.index.data(), a, nc, near.mask.data());  // the particle itself (r = 0)
                    const neighbours::CsrAssembler::Room room = assemble.room(nc + simd::compress_slack);
                    Real* r2_kept = near.r2_kept.data();
                    const std::size_t kept = simd::compress_columns(near.index.data(), std::array<const Real*, 1>{near.r2.data()},
                                                                    nc, near.mask.data(), room.index, std::array<Real*, 1>{r2_kept});
                    // tags for neighbours::extra_pairs: q8 = floor(256 r^2/(R h)^2) < 256
                    simd::truncate_to_bytes(r2_kept, Real(256) / (R * h * R * h), kept, room.tags);
                    assemble.record(a, kept);
                    return static_cast<index_t>(kept);
                };
                if (ps.is_fixed(a) && !solve_fixed) {  // frozen: h, rho and Omega as solved at set-up
                    ps.divv[a] = 0;
                    ps.shear2[a] = 0;
                    ps.w_self[a] = m_a * sigma * f0 / kernel::detail::ipow<Dim>(ps.h[a]);
                    if (lists) {
                        ensure(R * ps.h[a]);
                        emit(ps.h[a]);
                    }
                    continue;
                }

                // One pass over the candidates at h: the density sum and its h-derivative (grad-h term), and each
                // candidate's m_b F_ab / r (without sigma/h^(d+1)) kept in near.w, so that the velocity-gradient sums
                // are taken once, from the pass at which h converges (that pass also gives Omega).  Two loops, not
                // one: the eleven sums of one loop do not fit the vector registers.  Self included as the candidate
                // at r = 0.  (The neighbour count is the gather list's length, from emit: as a third sum here it made
                // GCC 12 keep every partial sum of this loop on the stack, a store and a reload per iteration.)
                struct Sums {
                    Real fsum = 0, gsum = 0;  // sum m_b f(q), sum m_b (d f + q f')
                };
                // (mass_of(j): m_b, from the column or, for equal masses, the one mass: the same bits either way)
                auto pass = [&](Real h_eval, auto mass_of) {
                    const std::size_t nc = near.size();
                    const Real hinv = Real(1) / h_eval;
                    const Real* r2 = near.r2.data();
                    Real* wb = near.w.data();
                    Real fsum = 0, gsum = 0;
                    SPMHD_SIMD(reduction(+ : fsum, gsum))
                    for (std::size_t j = 0; j < nc; ++j) {
                        const Real r = std::sqrt(r2[j]);
                        const Real q = r * hinv;
                        const Real f = K::template f<Dim>(q), df = K::template df<Dim>(q);
                        const Real mb = mass_of(j);
                        fsum += mb * f;
                        gsum += mb * (Real(Dim) * f + q * df);
                        wb[j] = r > 0 ? mb * df / r : Real(0);
                    }
                    return Sums{fsum, gsum};
                };
                auto evaluate = [&](Real h_eval) {
                    if (near.equal_masses) {
                        const Real mass = near.mass;
                        return pass(h_eval, [mass](std::size_t) { return mass; });
                    }
                    const Real* mb = near.m.data();
                    return pass(h_eval, [mb](std::size_t j) { return mb[j]; });
                };
                // sum_b m_b F_ab/r (v_a - v_b)^i r_ab^k over the candidates, from near.w of the last evaluate()
                auto velocity_gradient_sums = [&](Real (&g)[3][3]) {
                    const std::size_t nc = near.size();
                    const std::size_t nd = static_cast<std::size_t>(Dim);
                    const Real* wb = near.w.data();
                    // unused directions read direction 0 with a zero weight (no branch in the loop)
                    const Real* d0 = near.d[0].data();
                    const Real* d1 = near.d[std::min<std::size_t>(1, nd - 1)].data();
                    const Real* d2 = near.d[std::min<std::size_t>(2, nd - 1)].data();
                    const Real* v0 = near.v[0].data();
                    const Real* v1 = near.v[std::min<std::size_t>(1, nd - 1)].data();
                    const Real* v2 = near.v[std::min<std::size_t>(2, nd - 1)].data();
                    const Real on1 = Dim > 1 ? Real(1) : Real(0), on2 = Dim > 2 ? Real(1) : Real(0);
                    const Real va0 = va[0], va1 = va[std::min(1, Dim - 1)], va2 = va[std::min(2, Dim - 1)];
                    Real g00 = 0, g01 = 0, g02 = 0, g10 = 0, g11 = 0, g12 = 0, g20 = 0, g21 = 0, g22 = 0;
                    SPMHD_SIMD(reduction(+ : g00, g01, g02, g10, g11, g12, g20, g21, g22))
                    for (std::size_t j = 0; j < nc; ++j) {
                        const Real w = wb[j];
                        const Real x0 = d0[j], x1 = on1 * d1[j], x2 = on2 * d2[j];
                        const Real u0 = w * (va0 - v0[j]), u1 = on1 * w * (va1 - v1[j]), u2 = on2 * w * (va2 - v2[j]);
                        g00 += u0 * x0; g01 += u0 * x1; g02 += u0 * x2;
                        g10 += u1 * x0; g11 += u1 * x1; g12 += u1 * x2;
                        g20 += u2 * x0; g21 += u2 * x1; g22 += u2 * x2;
                    }
                    const Real gv[3][3] = {{g00, g01, g02}, {g10, g11, g12}, {g20, g21, g22}};
                    for (int i = 0; i < 3; ++i)
                        for (int k = 0; k < 3; ++k) g[i][k] = gv[i][k];
                };

                Real h = ps.h[a];
                Real h_lo = 0, h_hi = std::numeric_limits<Real>::infinity();
                std::array<Real, 8> history{};
                bool converged = false;
                int it = 0;
                Sums last;          // the sums of the last pass,
                Real h_eval = h;    // at this h
                for (; it < max_iter; ++it) {
                    history[static_cast<std::size_t>(it % 8)] = h;
                    if (R * h > half_box) break;  // reported below: kernel larger than half the periodic box
                    if (!near.covers(xa, R * h)) ensure(R * h);
                    const Real hinv = Real(1) / h;
                    last = evaluate(h);
                    h_eval = h;
                    const Real norm = sigma * kernel::detail::ipow<Dim>(hinv);
                    const Real sum = norm * last.fsum;
                    const Real dsum = -norm * hinv * last.gsum;
                    const Real rho_h = m_a * kernel::detail::ipow<Dim>(Real(hfact) * hinv);
                    const Real f = sum - rho_h;
                    const Real df = dsum + Real(Dim) * rho_h * hinv;
                    if (f < 0) h_lo = std::max(h_lo, h); else h_hi = std::min(h_hi, h);
                    Real h_new = df > 0 ? h - f / df : Real(-1);
                    if (df > 0 && std::abs(h_new - h) < Real(tol) * h) {  // converged (checked before the bracket,
                        h = h_new;                                         // which h itself may sit on)
                        converged = true;
                        ++it;
                        break;
                    }
                    if (!(h_new > h_lo && h_new < h_hi)) {  // Newton left the bracket: bisect or expand
                        if (std::isfinite(h_hi) && h_lo > 0) h_new = Real(0.5) * (h_lo + h_hi);
                        else h_new = f < 0 ? Real(1.5) * h : Real(0.7) * h;
                    }
                    const bool done = std::abs(h_new - h) < Real(tol) * h;
                    h = h_new;
                    if (done) { converged = true; ++it; break; }
                }
                max_it = std::max<index_t>(max_it, it);
                tot_it += it;
                if (!converged || !std::isfinite(h) || !(h > 0)) {
                    const std::string msg = detail::h_failure_message(a, xa, it, R * h > half_box, src->size(), m_a, history);
#pragma omp critical(spmhd_density_error)
                    if (a < first_fail) { first_fail = a; fail_message = msg; }
                    if (lists) assemble.record(a, 0);
                    continue;
                }
                // h = the converged root (h-rho consistent: rho = rho_h(h)); Omega and grad v from the last pass, at
                // h_eval, within the tolerance of h (Price 2012, eqs. 29 and 41)
                Real g[3][3];
                velocity_gradient_sums(g);  // (before ensure below may change the candidates)
                if (!near.covers(xa, R * h)) ensure(R * h);  // for the gather list at h
                const Real rho = m_a * kernel::detail::ipow<Dim>(Real(hfact) / h);
                const Real hinv_e = Real(1) / h_eval;
                const Real rho_e = m_a * kernel::detail::ipow<Dim>(Real(hfact) * hinv_e);
                const Real norm = sigma * kernel::detail::ipow<Dim>(hinv_e);
                const Real dsum_h = -norm * hinv_e * last.gsum;
                const Real omega = Real(1) + h_eval / (Real(Dim) * rho_e) * dsum_h;
                Mat<Dim, Dim, Real> gradv;  // -1/(Omega rho) sum_b m_b v_ab (x) grad W
                const Real scale = -norm * hinv_e / (omega * rho_e);
                for (int i = 0; i < Dim; ++i)
                    for (int k = 0; k < Dim; ++k) gradv(i, k) = scale * g[i][k];
                ps.h[a] = h;
                ps.rho[a] = rho;
                ps.omega[a] = omega;
                ps.w_self[a] = m_a * sigma * f0 / kernel::detail::ipow<Dim>(h);
                const Real divv = gradv.trace();
                const Mat<Dim, Dim, Real> S = Real(0.5) * (gradv + gradv.transpose()) -
                                              (divv / Real(Dim)) * Mat<Dim, Dim, Real>::Identity();
                ps.divv[a] = divv;
                ps.shear2[a] = (S.array() * S.array()).sum();
                nsum += emit(h);
            }
        };
        // guided, as in the force loop: long runs of neighbouring clusters per thread (their candidates stay in its
        // own caches), shorter towards the end for the balance
#pragma omp for schedule(guided)
        for (index_t k = 0; k < nclusters; ++k) {
            const index_t g_first = grid.cluster_group_begin(k), g_last = grid.cluster_group_end(k);
            bool share = g_last - g_first > 1;  // candidates found once for the cluster, then filtered per group
            Bounds b{};
            if (share) {
                const std::size_t first = grid.group_begin(g_first), last = grid.group_end(g_last - 1);
                b = bounds(first, last, nullptr);
                // a margin of round-off, so that each group's filter sees every particle its own query would find.
                // Not shared where the cluster's leaves hold more than most_candidates_per_member for each member,
                // or more than that for each member of its largest group are within reach: no group would then take
                // its candidates from the cluster's (process_group), and the copying stops there (32^3, 2 threads:
                // 59 bytes per particle less at 1000:1).  (A limit of the leaves' particles for the largest group
                // instead, which with the kept walks' skin hold some twice those within reach, left more clusters
                // unshared: the density phase 1.03 at 1000:1, 64^3.)
                const Real radius = b.radius * (Real(1) + Real(1e-10));
                std::size_t largest = 0;
                for (index_t g = g_first; g < g_last; ++g)
                    largest = std::max(largest, grid.group_end(g) - grid.group_begin(g));
                const std::size_t limit = most_candidates_per_member * (last - first);
                const std::size_t most_within = most_candidates_per_member * largest;
                share = kept ? detail::collect_kept_candidates(grid, box, slots, b.lo, b.hi, radius, shared, limit,
                                                               most_within,
                                                               kept->clusters[static_cast<std::size_t>(k)],
                                                               kept->skin)
                             : detail::collect_candidates(grid, box, slots, b.lo, b.hi, radius, shared, limit,
                                                          most_within);
            }
            for (index_t g = g_first; g < g_last; ++g) process_group(g, share ? &b : nullptr);
        }
        shared.release_excess();
        group.release_excess();
        own.release_excess();
        near.release_excess();
    }
    if (first_fail < n) throw PhysicsError("spmhd::compute_density: " + fail_message);
    if (gather) assemble.finish(*gather);
    stats.max_iterations = max_it;
    stats.total_iterations = tot_it;
    stats.neighbour_sum = nsum;
    stats.split_groups = split;
    return stats;
}

}  // namespace spmhd::hydro

#if defined(__clang__)
#pragma clang diagnostic pop
#endif
