// SPDX-License-Identifier: MIT
// CSR neighbour lists for variable h in gather, scatter and symmetric form, from a cell grid or brute force.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/uninitialised.hpp"
#include "spmhd/neighbours/cell_grid.hpp"

#include <algorithm>
#include <limits>
#include <cstdint>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace spmhd::neighbours {

/// Which pairs a list holds, with R the kernel support radius in units of h:
///   gather:    |r_ab| < R h_a               (the density sum of a)
///   scatter:   |r_ab| < R h_b               (the particles whose kernels reach a)
///   symmetric: |r_ab| < R max(h_a, h_b)     (every pair that interacts in the force loop)
struct Gather { static constexpr int id = 0; };
struct Scatter { static constexpr int id = 1; };
struct Symmetric { static constexpr int id = 2; };
inline constexpr Gather gather{};
inline constexpr Scatter scatter{};
inline constexpr Symmetric symmetric{};

template <class M>
concept Mode = std::is_same_v<M, Gather> || std::is_same_v<M, Scatter> || std::is_same_v<M, Symmetric>;

/// A neighbour's index in a list: 32 bits, which halves the lists' memory (the largest per-particle store) and
/// bounds a system at 2^32 - 1 particles (checked where lists are built).
using list_index_t = std::uint32_t;

/// Compressed-sparse-row list (Cabana's VerletLayoutCSR): neighbours of a are index[offset[a] .. offset[a+1]),
/// in a fixed order; a particle is never its own neighbour.
struct CsrList {
    std::vector<std::size_t> offset{0};
    std::vector<list_index_t> index;

    index_t particles() const noexcept { return static_cast<index_t>(offset.size()) - 1; }
    std::size_t count(index_t a) const noexcept { return offset[static_cast<std::size_t>(a) + 1] - offset[static_cast<std::size_t>(a)]; }
    const list_index_t* begin(index_t a) const noexcept { return index.data() + offset[static_cast<std::size_t>(a)]; }
    const list_index_t* end(index_t a) const noexcept { return index.data() + offset[static_cast<std::size_t>(a) + 1]; }
    std::size_t pairs() const noexcept { return index.size(); }
};

/// Throws std::length_error when n particles do not fit list_index_t.
inline void detail_check_list_size(index_t n) {
    if (n > index_t(std::numeric_limits<list_index_t>::max()))
        throw std::length_error("spmhd::neighbours: " + std::to_string(n) + " particles exceed the neighbour lists' "
                                "32-bit indices");
}

/// Assembles a CsrList from per-particle neighbour sets that the threads of one parallel loop produce in any
/// order: each thread appends to its own buffer and records where particle a's set lies; finish() copies the
/// sets in particle order, so the list does not depend on the number of threads or the schedule.
class CsrAssembler {
public:
    /// Prepare for n particles and up to omp_get_max_threads() threads (call outside the parallel region).  The
    /// buffers keep their capacity from one call to the next, so a steady state allocates nothing.
    void reset(index_t n) {
        detail_check_list_size(n);
        int threads = 1;
#ifdef _OPENMP
        threads = omp_get_max_threads();
#endif
        if (buffers_.size() < static_cast<std::size_t>(threads)) buffers_.resize(static_cast<std::size_t>(threads));
        for (auto& b : buffers_) b.clear();
        where_.resize(static_cast<std::size_t>(n));  // every particle records its slot once, so no clearing
    }
    /// One thread's buffer: resize() leaves new entries unwritten.
    using Buffer = uninitialised_vector<list_index_t>;
    /// The calling thread's buffer (inside the parallel region).
    Buffer& thread_buffer() { return buffers_[static_cast<std::size_t>(thread())]; }
    /// Particle a's neighbours are thread_buffer()[first, first + count) of the calling thread.
    void record(index_t a, std::size_t first, std::size_t count) {
        where_[static_cast<std::size_t>(a)] = Slot{static_cast<std::uint32_t>(thread()), static_cast<std::uint32_t>(count), first};
    }
    /// Read as a list (what finish() would copy): the neighbours of a are [begin(a), end(a)).
    index_t particles() const noexcept { return static_cast<index_t>(where_.size()); }
    std::size_t count(index_t a) const noexcept { return where_[static_cast<std::size_t>(a)].count; }
    const list_index_t* begin(index_t a) const noexcept {
        const Slot& s = where_[static_cast<std::size_t>(a)];
        return buffers_[static_cast<std::size_t>(s.thread)].data() + s.first;
    }
    const list_index_t* end(index_t a) const noexcept { return begin(a) + count(a); }
    std::size_t pairs() const noexcept {
        std::size_t p = 0;
        for (const auto& b : buffers_) p += b.size();
        return p;
    }

    /// The list, written into `list` (its storage reused).
    void finish(CsrList& list) const {
        const std::size_t n = where_.size();
        list.offset.resize(n + 1);
        list.offset[0] = 0;
        for (std::size_t a = 0; a < n; ++a) list.offset[a + 1] = list.offset[a] + where_[a].count;
        list.index.resize(list.offset.back());
#pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) {
            const Slot& s = where_[a];
            const auto src = buffers_[static_cast<std::size_t>(s.thread)].begin() + static_cast<std::ptrdiff_t>(s.first);
            std::copy(src, src + static_cast<std::ptrdiff_t>(s.count), list.index.begin() + static_cast<std::ptrdiff_t>(list.offset[a]));
        }
    }
    CsrList finish() const {
        CsrList list;
        finish(list);
        return list;
    }

private:
    struct Slot { std::uint32_t thread = 0, count = 0; std::size_t first = 0; };
    static int thread() noexcept {
#ifdef _OPENMP
        return omp_get_thread_num();
#else
        return 0;
#endif
    }
    std::vector<Buffer> buffers_;
    std::vector<Slot> where_;
};

namespace detail {
template <Mode M, class Real>
constexpr bool accept(Real r2, Real ra, Real rb) noexcept {
    if constexpr (M::id == 0) return r2 < ra * ra;
    else if constexpr (M::id == 1) return r2 < rb * rb;
    else { const Real rm = ra > rb ? ra : rb; return r2 < rm * rm; }
}

template <int Dim, class Real>
void check_periodic_reach(const Box<Dim, Real>& box, Real radius) {
    for (int k = 0; k < Dim; ++k)
        if (box.periodic[k] && radius > Real(0.5) * box.length(k))
            throw PhysicsError("spmhd::neighbours: a kernel radius of " + std::to_string(radius) +
                                     " exceeds half the periodic box length " + std::to_string(box.length(k)) +
                                     " in direction " + std::to_string(k) +
                                     " (minimum image); use a wider box or more particles");
}
}  // namespace detail

/// The gather list: |r_ab| < R h_a, each particle querying the grid with its own radius.
template <int Dim, class Real>
CsrList build_gather(const CellGrid<Dim, Real>& grid, const Box<Dim, Real>& box,
                     const Eigen::Array<Real, Eigen::Dynamic, Dim>& x, const Eigen::Array<Real, Eigen::Dynamic, 1>& h,
                     Real R) {
    const index_t n = x.rows();
    const Real hmax = n > 0 ? h.maxCoeff() : Real(0);
    detail::check_periodic_reach(box, R * hmax);
    CsrList list;
    list.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    auto visit = [&](index_t a, auto&& emit) {
        const Vec<Dim, Real> xa = x.row(a).transpose().matrix();
        const Real ra = R * h[a];
        grid.for_each_candidate(xa, ra, [&](index_t b) {
            if (b == a) return;
            Vec<Dim, Real> d = xa - x.row(b).transpose().matrix();
            box.minimum_image(d);
            if (d.squaredNorm() < ra * ra) emit(b);
        });
    };
    // one pass: each thread fills its own contiguous block of particles, then the blocks are concatenated
    // (the result does not depend on the number of threads)
    detail_check_list_size(n);
    std::vector<std::vector<list_index_t>> chunk_index;
    std::vector<index_t> chunk_first;
#pragma omp parallel
    {
#ifdef _OPENMP
        const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
#else
        const int nt = 1, tid = 0;
#endif
#pragma omp single
        {
            chunk_index.resize(static_cast<std::size_t>(nt));
            chunk_first.resize(static_cast<std::size_t>(nt) + 1);
            for (int t = 0; t <= nt; ++t) chunk_first[static_cast<std::size_t>(t)] = n * t / nt;
        }
        auto& mine = chunk_index[static_cast<std::size_t>(tid)];
        for (index_t a = chunk_first[static_cast<std::size_t>(tid)]; a < chunk_first[static_cast<std::size_t>(tid) + 1]; ++a) {
            const std::size_t before = mine.size();
            visit(a, [&](index_t b) { mine.push_back(static_cast<list_index_t>(b)); });
            list.offset[static_cast<std::size_t>(a) + 1] = mine.size() - before;
        }
    }
    for (std::size_t a = 1; a < list.offset.size(); ++a) list.offset[a] += list.offset[a - 1];
    list.index.resize(list.offset.back());
    for (std::size_t t = 0; t < chunk_index.size(); ++t)
        std::copy(chunk_index[t].begin(), chunk_index[t].end(),
                  list.index.begin() + static_cast<std::ptrdiff_t>(list.offset[static_cast<std::size_t>(chunk_first[t])]));
    return list;
}

/// The transpose of a list: b is in T[a] iff a is in L[b]; T[a] is in increasing order of b.  Written into t, with
/// `fill` as scratch.
inline void transpose(const CsrList& l, CsrList& t, std::vector<std::size_t>& fill) {
    const index_t n = l.particles();
    t.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for (list_index_t b : l.index) ++t.offset[static_cast<std::size_t>(b) + 1];
    for (std::size_t a = 1; a < t.offset.size(); ++a) t.offset[a] += t.offset[a - 1];
    t.index.resize(l.index.size());
    fill.assign(t.offset.begin(), t.offset.end() - 1);
    for (index_t b = 0; b < n; ++b)
        for (const list_index_t* it = l.begin(b); it != l.end(b); ++it)
            t.index[fill[static_cast<std::size_t>(*it)]++] = static_cast<list_index_t>(b);
}
inline CsrList transpose(const CsrList& l) {
    CsrList t;
    std::vector<std::size_t> fill;
    transpose(l, t, fill);
    return t;
}

/// Scratch of merge() and symmetric_from_gather(), kept between calls so that a steady state allocates nothing.
struct ListWorkspace {
    std::vector<std::vector<list_index_t>> chunks;  ///< per thread: its block of the union
    std::vector<std::vector<index_t>> marks;   ///< per thread: mark[b] = stamp of the particle whose union holds b
    std::vector<index_t> chunk_first;
    index_t epoch = 0;                         ///< marks from earlier calls are below epoch * n
    std::vector<std::vector<std::pair<list_index_t, list_index_t>>> extras;  ///< per thread: (b, a) pairs
    std::vector<std::size_t> fill;
};

/// The union of two lists, particle by particle: g's neighbours in their order, then those of s not in g.
/// O(pairs) with a per-thread marker array (no sorting); each thread fills a contiguous block of particles.
inline void merge(const CsrList& g, const CsrList& s, CsrList& u, ListWorkspace& ws) {
    const index_t n = g.particles();
    u.offset.resize(static_cast<std::size_t>(n) + 1);
    u.offset[0] = 0;
    const index_t base = ++ws.epoch * (n + 1);  // stamps of this call: base + a, above every earlier one
#pragma omp parallel
    {
#ifdef _OPENMP
        const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
#else
        const int nt = 1, tid = 0;
#endif
#pragma omp single
        {
            if (ws.chunks.size() < static_cast<std::size_t>(nt)) ws.chunks.resize(static_cast<std::size_t>(nt));
            if (ws.marks.size() < static_cast<std::size_t>(nt)) ws.marks.resize(static_cast<std::size_t>(nt));
            ws.chunk_first.resize(static_cast<std::size_t>(nt) + 1);
            for (int t = 0; t <= nt; ++t) ws.chunk_first[static_cast<std::size_t>(t)] = n * t / nt;
        }
        auto& mine = ws.chunks[static_cast<std::size_t>(tid)];
        mine.clear();
        auto& mark = ws.marks[static_cast<std::size_t>(tid)];
        if (mark.size() != static_cast<std::size_t>(n)) mark.assign(static_cast<std::size_t>(n), -1);
        const index_t lo = ws.chunk_first[static_cast<std::size_t>(tid)], hi = ws.chunk_first[static_cast<std::size_t>(tid) + 1];
        for (index_t a = lo; a < hi; ++a) {
            const std::size_t before = mine.size();
            const index_t stamp = base + a;
            for (const list_index_t* it = g.begin(a); it != g.end(a); ++it) {
                mark[static_cast<std::size_t>(*it)] = stamp;
                mine.push_back(*it);
            }
            for (const list_index_t* it = s.begin(a); it != s.end(a); ++it)
                if (mark[static_cast<std::size_t>(*it)] != stamp) mine.push_back(*it);
            u.offset[static_cast<std::size_t>(a) + 1] = mine.size() - before;
        }
    }
    for (std::size_t a = 1; a < u.offset.size(); ++a) u.offset[a] += u.offset[a - 1];
    u.index.resize(u.offset.back());
    const std::size_t threads = ws.chunk_first.size() - 1;
    for (std::size_t t = 0; t < threads; ++t)
        std::copy(ws.chunks[t].begin(), ws.chunks[t].end(),
                  u.index.begin() + static_cast<std::ptrdiff_t>(u.offset[static_cast<std::size_t>(ws.chunk_first[t])]));
}
inline CsrList merge(const CsrList& g, const CsrList& s) {
    CsrList u;
    ListWorkspace ws;
    merge(g, s, u, ws);
    return u;
}

/// The symmetric list |r_ab| < R max(h_a, h_b) from a gather list |r_ab| < R h_a built by the density pass, in
/// which b is a neighbour of a iff r2_ab < R h_a R h_a with r2_ab = sum_k d_k^2 over the minimum-image components
/// in order (hydro::compute_density's test, bitwise): sym(a) = gather(a), then the particles c with a in gather(c)
/// but not c in gather(a) (r2 >= R h_a R h_a), in increasing c.  Only those few extra pairs are stored on the side:
/// no transposed list.  Each thread handles a contiguous block of particles; the result is independent of the
/// number of threads.  `g` is a CsrList or the density pass's CsrAssembler (read in place).
template <class List, int Dim, class Real>
void symmetric_from_gather(const List& g, const Box<Dim, Real>& box,
                           const Eigen::Array<Real, Eigen::Dynamic, Dim>& x,
                           const Eigen::Array<Real, Eigen::Dynamic, 1>& h, Real R, CsrList& out, ListWorkspace& ws) {
    const index_t n = g.particles();
    Real L[Dim], half_L[Dim];
    for (int k = 0; k < Dim; ++k) {
        L[k] = box.length(k);
        half_L[k] = box.periodic[k] ? Real(0.5) * L[k] : std::numeric_limits<Real>::infinity();
    }
    int threads = 1;
#pragma omp parallel
    {
#ifdef _OPENMP
        const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
#else
        const int nt = 1, tid = 0;
#endif
#pragma omp single
        {
            threads = nt;
            if (ws.extras.size() < static_cast<std::size_t>(nt)) ws.extras.resize(static_cast<std::size_t>(nt));
        }
        auto& mine = ws.extras[static_cast<std::size_t>(tid)];
        mine.clear();
        const index_t lo = n * tid / nt, hi = n * (tid + 1) / nt;
        for (index_t a = lo; a < hi; ++a)
            for (const list_index_t* it = g.begin(a); it != g.end(a); ++it) {
                const index_t b = *it;
                Real r2 = 0;
                for (int k = 0; k < Dim; ++k) {
                    Real dk = x(b, k) - x(a, k);  // as b's own density pass saw it
                    dk = dk > half_L[k] ? dk - L[k] : (dk < -half_L[k] ? dk + L[k] : dk);
                    r2 += dk * dk;
                }
                const Real hb = h[b];
                if (!(r2 < R * hb * R * hb)) mine.emplace_back(static_cast<list_index_t>(b), static_cast<list_index_t>(a));
            }
    }
    // offsets: gather counts plus extras
    out.offset.resize(static_cast<std::size_t>(n) + 1);
    out.offset[0] = 0;
    for (index_t a = 0; a < n; ++a) out.offset[static_cast<std::size_t>(a) + 1] = g.count(a);
    for (int t = 0; t < threads; ++t)
        for (const auto& e : ws.extras[static_cast<std::size_t>(t)]) ++out.offset[static_cast<std::size_t>(e.first) + 1];
    for (std::size_t a = 1; a < out.offset.size(); ++a) out.offset[a] += out.offset[a - 1];
    out.index.resize(out.offset.back());
#pragma omp parallel for schedule(static)
    for (index_t a = 0; a < n; ++a)
        std::copy(g.begin(a), g.end(a), out.index.begin() + static_cast<std::ptrdiff_t>(out.offset[static_cast<std::size_t>(a)]));
    ws.fill.resize(static_cast<std::size_t>(n));
    for (index_t a = 0; a < n; ++a)
        ws.fill[static_cast<std::size_t>(a)] = out.offset[static_cast<std::size_t>(a)] + g.count(a);
    for (int t = 0; t < threads; ++t)  // in thread order, each in increasing a: extras(b) in increasing a
        for (const auto& e : ws.extras[static_cast<std::size_t>(t)]) out.index[ws.fill[e.first]++] = e.second;
}

/// The symmetric list as the union of any list g with its transpose (for lists not built by the density pass).
inline CsrList symmetric_from_gather(const CsrList& g) { return merge(g, transpose(g)); }

/// Build a list of kind M from a cell grid (any cell size; R = kernel support in units of h).
/// Every particle queries only its own radius R h_a, so clustered distributions stay cheap:
/// scatter is the transpose of gather and symmetric their union.
template <Mode M, int Dim, class Real>
CsrList build(const CellGrid<Dim, Real>& grid, const Box<Dim, Real>& box,
              const Eigen::Array<Real, Eigen::Dynamic, Dim>& x, const Eigen::Array<Real, Eigen::Dynamic, 1>& h,
              Real R, M) {
    CsrList g = build_gather(grid, box, x, h, R);
    if constexpr (M::id == 0) return g;
    else if constexpr (M::id == 1) return transpose(g);
    else return merge(g, transpose(g));
}

/// A cell size for lists of particles with smoothing lengths h: R times the median h (cells sized to the
/// typical kernel, not the largest one, so that a few large particles do not make every query expensive).
template <class Real>
Real typical_cell_size(const Eigen::Array<Real, Eigen::Dynamic, 1>& h, Real R) {
    if (h.size() == 0) return R;
    std::vector<Real> copy(h.data(), h.data() + h.size());
    auto mid = copy.begin() + static_cast<std::ptrdiff_t>(copy.size() / 2);
    std::nth_element(copy.begin(), mid, copy.end());
    return R * *mid;
}

/// Brute-force O(N^2) list of kind M: the oracle the tests compare the grid with.
template <Mode M, int Dim, class Real>
CsrList brute_force(const Box<Dim, Real>& box, const Eigen::Array<Real, Eigen::Dynamic, Dim>& x,
                    const Eigen::Array<Real, Eigen::Dynamic, 1>& h, Real R, M) {
    const index_t n = x.rows();
    CsrList list;
    list.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for (index_t a = 0; a < n; ++a) {
        const Vec<Dim, Real> xa = x.row(a).transpose().matrix();
        for (index_t b = 0; b < n; ++b) {
            if (b == a) continue;
            Vec<Dim, Real> d = xa - x.row(b).transpose().matrix();
            box.minimum_image(d);
            if (detail::accept<M>(d.squaredNorm(), R * h[a], R * h[b])) list.index.push_back(static_cast<list_index_t>(b));
        }
        list.offset[static_cast<std::size_t>(a) + 1] = list.index.size();
    }
    return list;
}

}  // namespace spmhd::neighbours
