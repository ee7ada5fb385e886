// SPDX-License-Identifier: MIT
// CSR neighbour lists for variable h in gather, scatter and symmetric form, from a cell grid or brute force.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/cache_line.hpp"
#include "spmhd/core/compiler.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/squared_distance.hpp"
#include "spmhd/core/uninitialised.hpp"
#include "spmhd/neighbours/cell_grid.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <memory>
#include <cstdint>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
#include <immintrin.h>
#define SPMHD_LIST_AVX512 1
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

namespace detail {
struct Team {
    int size = 1, rank = 0;
};
/// The calling thread's team size and number inside a parallel region (1 and 0 without OpenMP).
inline Team team() noexcept {
#ifdef _OPENMP
    return {omp_get_num_threads(), omp_get_thread_num()};
#else
    return {};
#endif
}
}  // namespace detail

/// A neighbour's index in a list: 32 bits, which halves the lists' memory (the largest per-particle store) and
/// bounds a system at 2^32 - 1 particles (checked where lists are built).
using list_index_t = std::uint32_t;

/// Particle a's neighbours as at most two contiguous parts, read where they lie: first[0 .. n1), then
/// second[0 .. n2) (the view the pair loops take of a list, whatever its layout).
struct ListParts {
    const list_index_t* first = nullptr;
    std::size_t n1 = 0;
    const list_index_t* second = nullptr;
    std::size_t n2 = 0;
};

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
    /// a's neighbours as one part.
    ListParts parts(index_t a) const noexcept { return {begin(a), count(a), nullptr, 0}; }
};

/// Throws std::length_error when n particles do not fit list_index_t.
inline void detail_check_list_size(index_t n) {
    if (n > index_t(std::numeric_limits<list_index_t>::max()))
        throw std::length_error("spmhd::neighbours: " + std::to_string(n) + " particles exceed the neighbour lists' "
                                "32-bit indices");
}

/// Assembles a CsrList from per-particle neighbour sets that the threads of one parallel loop produce in any
/// order: each thread writes its particles' sets one after another into blocks of a shared pool (room(), then
/// record()) and records where particle a's set lies; the list can be read in place (begin(a), count(a)) or copied in
/// particle order (finish()), and does not depend on the number of threads or the schedule.  The pool's blocks (of
/// block_entries entries, or one particle's set where that is longer) are kept from one call to the next, so a steady
/// state allocates nothing; memory is the list's plus at most a partly filled block per thread, however unevenly the
/// threads share the work (with one growing buffer per thread, each took up to twice its largest share, and its
/// reallocations in a step held the old and the new buffer at once).
class CsrAssembler {
public:
    /// Entries per block: 16 Ki (80 KB with the tags), some 270 particles' sets in 3D.
    static constexpr std::size_t block_entries = std::size_t(1) << 14;

    CsrAssembler() = default;
    CsrAssembler(CsrAssembler&&) noexcept = default;  // (the blocks stay where they are: the sets' places hold)
    CsrAssembler& operator=(CsrAssembler&&) noexcept = default;
    /// A deep copy (so that a System can be copied): the blocks in use copied, the sets' places moved to the copies.
    CsrAssembler(const CsrAssembler& other) { copy_from(other); }
    CsrAssembler& operator=(const CsrAssembler& other) {
        if (this != &other) copy_from(other);
        return *this;
    }

    /// Prepare for n particles and up to omp_get_max_threads() threads (call outside the parallel region), every
    /// block free again (the last list is then invalid); the blocks beyond 1 + 1/16 times what the last call used,
    /// plus one per thread, are given back (e.g. what the set-up's first h iteration from a poor guess took: with
    /// twice kept, 125 blocks stayed where the steps use some 112 at 1000:1, 32^3: peak ~8 bytes per particle
    /// more).  `tagged`: the sets will be written with their tags (tags()).
    void reset(index_t n, bool tagged = true) {
        detail_check_list_size(n);
        int threads = 1;
#ifdef _OPENMP
        threads = omp_get_max_threads();
#endif
        if (cursor_.size() < static_cast<std::size_t>(threads)) cursor_.resize(static_cast<std::size_t>(threads));
        for (auto& c : cursor_) c.value = Cursor{};
        const std::size_t keep = next_block_ + next_block_ / 16 + static_cast<std::size_t>(threads);
        if (next_block_ > 0 && blocks_.size() > keep) blocks_.resize(keep);
        next_block_ = 0;
        tagged_ = tagged;
        where_.resize(static_cast<std::size_t>(n));  // every particle records its slot once, so no clearing
    }
    /// Where the calling thread writes its next particle's set: room for `most` entries and their tags.
    struct Room {
        list_index_t* index;
        std::uint8_t* tags;
    };
    /// Room for up to `most` entries (and their tags) for the calling thread's next particle, contiguous, in its
    /// current block or, where that has less room left, in a new one (inside the parallel region).
    Room room(std::size_t most) {
        Cursor& c = cursor_[static_cast<std::size_t>(thread())].value;
        if (c.block == nullptr || c.block->size() - c.used < most) {
#pragma omp critical(spmhd_csr_assembler_blocks)
            {  // (the blocks live on the heap: a block's address holds while the vector of them grows)
                if (next_block_ == blocks_.size()) blocks_.push_back(std::make_unique<Block>());
                c.block = blocks_[next_block_++].get();
            }
            c.block->reserve(std::max(most, block_entries));
            c.used = 0;
        }
        return {c.block->index.data() + c.used, c.block->tags.data() + c.used};
    }
    /// Particle a's set is the first `count` entries of the calling thread's last room() (count 0: none needed).
    void record(index_t a, std::size_t count) {
        Cursor& c = cursor_[static_cast<std::size_t>(thread())].value;
        if (count == 0) {
            where_[static_cast<std::size_t>(a)] = Slot{};
            return;
        }
        where_[static_cast<std::size_t>(a)] =
            Slot{c.block, static_cast<std::uint32_t>(count), static_cast<std::uint32_t>(c.used)};
        c.used += count;
        c.pairs += count;
    }
    /// True when every set was written with its tags (reset(n, true)) and there is at least one pair.
    bool tagged() const noexcept { return tagged_ && pairs() > 0; }
    /// The tags of a's set, q8 = floor(256 r_ab^2 / (R h_a)^2) as the density pass writes them, which lets
    /// extra_pairs skip the pairs that are surely inside the neighbour's kernel.
    const std::uint8_t* tags(index_t a) const noexcept {
        const Slot& s = where_[static_cast<std::size_t>(a)];
        return s.count == 0 ? nullptr : s.block->tags.data() + s.first;
    }
    /// Read as a list (what finish() would copy): the neighbours of a are [begin(a), end(a)).
    index_t particles() const noexcept { return static_cast<index_t>(where_.size()); }
    std::size_t count(index_t a) const noexcept { return where_[static_cast<std::size_t>(a)].count; }
    const list_index_t* begin(index_t a) const noexcept {
        const Slot& s = where_[static_cast<std::size_t>(a)];
        return s.count == 0 ? nullptr : s.block->index.data() + s.first;
    }
    const list_index_t* end(index_t a) const noexcept { return begin(a) + count(a); }
    std::size_t pairs() const noexcept {
        std::size_t p = 0;
        for (const auto& c : cursor_) p += c.value.pairs;
        return p;
    }

    /// After the particles were permuted (particle j is the one `order[j]` was; inverse[order[j]] = j): the sets
    /// renamed in place, particle j's set the one order[j] had, each entry b now inverse[b] (same order, same tags).
    void relabel(const index_t* order, const list_index_t* inverse) {
        const std::size_t n = where_.size();
#pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) {  // (each entry belongs to one particle's set)
            const Slot& s = where_[a];
            if (s.count == 0) continue;
            list_index_t* e = s.block->index.data() + s.first;
            for (std::uint32_t k = 0; k < s.count; ++k) e[k] = inverse[e[k]];
        }
        // where_[j] = the old where_[order[j]], in place along the permutation's cycles (a bit per particle aside)
        std::vector<bool> done(n, false);
        for (std::size_t start = 0; start < n; ++start) {
            if (done[start]) continue;
            const Slot first = where_[start];
            std::size_t j = start;
            for (auto from = static_cast<std::size_t>(order[j]); from != start; from = static_cast<std::size_t>(order[j])) {
                where_[j] = where_[from];
                done[j] = true;
                j = from;
            }
            where_[j] = first;
            done[j] = true;
        }
    }

    /// The list, written into `list` (its storage reused).
    void finish(CsrList& list) const {
        const std::size_t n = where_.size();
        list.offset.assign(n + 1, 0);
        for (std::size_t a = 0; a < n; ++a) list.offset[a + 1] = list.offset[a] + where_[a].count;
        list.index.resize(list.offset.back());
#pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) {
            const list_index_t* src = begin(static_cast<index_t>(a));
            std::copy(src, src + where_[a].count, list.index.begin() + static_cast<std::ptrdiff_t>(list.offset[a]));
        }
    }
    CsrList finish() const {
        CsrList list;
        finish(list);
        return list;
    }

private:
    struct Block {
        uninitialised_vector<list_index_t> index;
        uninitialised_vector<std::uint8_t> tags;
        std::size_t size() const noexcept { return index.size(); }
        void reserve(std::size_t n) {
            if (index.size() < n) index.resize(n), tags.resize(n);
        }
    };
    struct Cursor {
        Block* block = nullptr;  // the block being filled
        std::size_t used = 0, pairs = 0;
    };
    struct Slot { Block* block = nullptr; std::uint32_t count = 0, first = 0; };
    void copy_from(const CsrAssembler& other) {
        std::unordered_map<const Block*, Block*> copy_of{{nullptr, nullptr}};
        blocks_.clear();
        for (std::size_t i = 0; i < other.next_block_; ++i) {
            blocks_.push_back(std::make_unique<Block>(*other.blocks_[i]));
            copy_of[other.blocks_[i].get()] = blocks_.back().get();
        }
        next_block_ = other.next_block_;
        cursor_ = other.cursor_;
        for (auto& c : cursor_) c.value.block = copy_of.at(c.value.block);  // (the blocks in use, as room() takes them)
        where_ = other.where_;
        for (auto& slot : where_) {  // a set from before the last reset(), in a block now free, is not part of the list
            const auto it = copy_of.find(slot.block);
            slot = it == copy_of.end() ? Slot{} : Slot{it->second, slot.count, slot.first};
        }
        tagged_ = other.tagged_;
    }
    static int thread() noexcept {
#ifdef _OPENMP
        return omp_get_thread_num();
#else
        return 0;
#endif
    }
    std::vector<std::unique_ptr<Block>> blocks_;
    std::size_t next_block_ = 0;
    // each thread's cursor moves once a particle: on a cache line of its own, not sharing one
    std::vector<CacheLinePadded<Cursor>> cursor_;
    std::vector<Slot> where_;
    bool tagged_ = false;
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

/// No per-thread scratch (for fill_in_blocks).
struct NoScratch {};

/// Fills `list` with n particles' neighbours in one parallel pass: each thread takes a contiguous block of particles
/// and, in increasing a, calls fill(a, out, scratch) to append the neighbours of a to its own buffer `out` (`scratch`:
/// the thread's own copy of the argument); the blocks are then concatenated, so the list does not depend on the
/// number of threads.
template <class Scratch, class Fill>
void fill_in_blocks(index_t n, const Scratch& scratch, CsrList& list, Fill&& fill) {
    list.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    std::vector<std::vector<list_index_t>> blocks;
    std::vector<index_t> block_first;
#pragma omp parallel
    {
        const detail::Team team = detail::team();
        const int nt = team.size, tid = team.rank;
#pragma omp single
        {
            blocks.resize(static_cast<std::size_t>(nt));
            block_first.resize(static_cast<std::size_t>(nt) + 1);
            for (int t = 0; t <= nt; ++t) block_first[static_cast<std::size_t>(t)] = n * t / nt;
        }
        auto& mine = blocks[static_cast<std::size_t>(tid)];
        Scratch own = scratch;
        for (index_t a = block_first[static_cast<std::size_t>(tid)]; a < block_first[static_cast<std::size_t>(tid) + 1]; ++a) {
            const std::size_t before = mine.size();
            fill(a, mine, own);
            list.offset[static_cast<std::size_t>(a) + 1] = mine.size() - before;
        }
    }
    for (std::size_t a = 1; a < list.offset.size(); ++a) list.offset[a] += list.offset[a - 1];
    list.index.resize(list.offset.back());
    for (std::size_t t = 0; t < blocks.size(); ++t)
        std::copy(blocks[t].begin(), blocks[t].end(),
                  list.index.begin() + static_cast<std::ptrdiff_t>(list.offset[static_cast<std::size_t>(block_first[t])]));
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
    detail_check_list_size(n);
    CsrList list;
    detail::fill_in_blocks(n, detail::NoScratch{}, list,
                           [&](index_t a, std::vector<list_index_t>& out, detail::NoScratch&) {
        const Vec<Dim, Real> xa = x.row(a).transpose().matrix();
        const Real ra = R * h[a];
        grid.for_each_candidate(xa, ra, [&](index_t b) {
            if (b == a) return;
            Vec<Dim, Real> d = xa - x.row(b).transpose().matrix();
            box.minimum_image(d);
            if (d.squaredNorm() < ra * ra) out.push_back(static_cast<list_index_t>(b));
        });
    });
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

/// A pair of extra_pairs(): `neighbour` belongs in the list of `row`.
struct ExtraPair {
    list_index_t row, neighbour;
};
/// Room that extra_pairs() may keep the pairs it finds in while it sorts them into their list, e.g. in the step's
/// scratch: `size` pairs from `data` (none: the workspace's vectors hold them).
struct PairRoom {
    ExtraPair* data = nullptr;
    std::size_t size = 0;
};

/// Scratch of extra_pairs() and symmetric_from_gather(), kept between calls so that a steady state allocates nothing.
struct ListWorkspace {
    std::vector<CacheLinePadded<std::vector<ExtraPair>>> extras;  ///< per thread: the pairs beyond its room
    std::vector<std::size_t> in_room;                             ///< per thread: its pairs in the room
};

namespace detail {
/// `list` (its storage reused) over n particles from the pairs that for_each_pair(f) hands to f, in that order: each
/// row holds the neighbours of its pairs in their order (a counting sort; for_each_pair is called twice).  Each row's
/// offset serves as its cursor while it fills, so no array of cursors beside the list (8 bytes per particle) is
/// needed: after the fill offset[b] is where row b + 1 starts, and the offsets are shifted back by one row.
template <class ForEachPair>
void fill_by_rows(CsrList& list, index_t n, ForEachPair&& for_each_pair) {
    list.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for_each_pair([&](const ExtraPair& e) { ++list.offset[static_cast<std::size_t>(e.row) + 1]; });
    for (std::size_t a = 1; a < list.offset.size(); ++a) list.offset[a] += list.offset[a - 1];
    list.index.resize(list.offset.back());
    // offset[b] is row b's cursor: afterwards, row b + 1's start
    for_each_pair([&](const ExtraPair& e) { list.index[list.offset[e.row]++] = e.neighbour; });
    for (std::size_t b = list.offset.size() - 1; b > 0; --b) list.offset[b] = list.offset[b - 1];
    list.offset[0] = 0;
}
}  // namespace detail

/// The union of two lists over the same particles, particle by particle: g's neighbours in their order, then those
/// of s not in g, in s's order.  O(pairs), with a marker array per thread (mark[b] == a: b is in g(a)).
inline CsrList merge(const CsrList& g, const CsrList& s) {
    const index_t n = g.particles();
    CsrList u;
    detail::fill_in_blocks(n, std::vector<index_t>(static_cast<std::size_t>(n), -1), u,
                           [&](index_t a, std::vector<list_index_t>& out, std::vector<index_t>& mark) {
        for (const list_index_t* it = g.begin(a); it != g.end(a); ++it) {
            mark[static_cast<std::size_t>(*it)] = a;
            out.push_back(*it);
        }
        for (const list_index_t* it = s.begin(a); it != s.end(a); ++it)
            if (mark[static_cast<std::size_t>(*it)] != a) out.push_back(*it);
    });
    return u;
}

namespace detail {
/// Of `len` <= 8 neighbours b = nb[i] of a with tags q8[i] (CsrAssembler: floor(256 r^2/(R h_a)^2)), the bits i of
/// those whose tag cannot show that a lies inside b's kernel: not (q8 + 1) bound < (R h_b)^2, with bound = (R h_a)^2
/// (1 + 1e-9)/256 (extra_pairs).  Vectorised with a masked tail (the 8 h_b by scalar loads).  Always inlined: GCC 12
/// left it a call per 8 pairs (3.8% of the step's samples), and inlined the neighbour phase takes 0.93 of the time.
template <class Real>
[[gnu::always_inline]] inline unsigned tag_undecided(const list_index_t* nb, const std::uint8_t* q8, std::size_t len,
                                                     const Real* h, Real bound, Real R) noexcept {
#if defined(SPMHD_LIST_AVX512)
    if constexpr (std::is_same_v<Real, double>) {
        const __mmask8 lanes = static_cast<__mmask8>(len >= 8 ? 0xFFu : (1u << len) - 1u);
        // h_b by scalar loads (a vgatherdpd of 8 takes longer here); lanes past len read h[nb[0]], so nb[0] must be
        // readable even for len 0 (extra_pairs calls it with len >= 1)
        auto at = [&](std::size_t i) { return h[nb[i < len ? i : 0]]; };
        const __m512d hb = _mm512_set_pd(at(7), at(6), at(5), at(4), at(3), at(2), at(1), at(0));
        // (the zero-masking form: GCC 12 warns of the plain one's undefined source)
        const __m512d q = _mm512_maskz_cvtepi32_pd(0xFF, _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(lanes, q8)));
        const __m512d rhb = _mm512_mul_pd(_mm512_set1_pd(R), hb);
        const __mmask8 inside = _mm512_mask_cmp_pd_mask(
            lanes, _mm512_mul_pd(_mm512_add_pd(q, _mm512_set1_pd(1.0)), _mm512_set1_pd(bound)),
            _mm512_mul_pd(rhb, rhb), _CMP_LT_OQ);
        return unsigned(lanes) & ~unsigned(inside);
    }
#endif
    unsigned bits = 0;
    for (std::size_t i = 0; i < len; ++i) {
        const Real hb = h[nb[i]];
        bits |= ((Real(q8[i]) + Real(1)) * bound < R * hb * R * hb ? 0u : 1u) << i;
    }
    return bits;
}
}  // namespace detail

/// The pairs that complete a gather list |r_ab| < R h_a built by the density pass to the symmetric list
/// |r_ab| < R max(h_a, h_b): extra(a) = the particles c with a in gather(c) but c not in gather(a), in increasing c.
/// b is in gather(a) iff r2_ab < R h_a R h_a with r2_ab = sum_k d_k^2 over the minimum-image components in order
/// (hydro::compute_density's test, bitwise: both sum with add_square), so c is in extra(a) iff r2_ca >= R h_a R h_a.
/// Only these few pairs are stored: no transposed list.  The test runs as one vectorised loop per particle; where the
/// density pass tagged each pair with its quantised r^2/(R h_a)^2 (CsrAssembler::tagged), only h_b is gathered and
/// the exact test (positions gathered) runs for the few pairs that the tag cannot decide.  Each thread handles a
/// contiguous block of particles and the result is independent of the number of threads.  `g` is a CsrList or the
/// density pass's CsrAssembler.  The pairs found wait in `room` (each thread an equal part of it), those beyond a
/// thread's part in its vector of the workspace; given a room, the vectors' memory is given back afterwards (System
/// lends its idle step scratch, so that the pairs take no memory of their own).
template <class List, int Dim, class Real>
void extra_pairs(const List& g, const Box<Dim, Real>& box, const Eigen::Array<Real, Eigen::Dynamic, Dim>& x,
                 const Eigen::Array<Real, Eigen::Dynamic, 1>& h, Real R, CsrList& extra, ListWorkspace& ws,
                 PairRoom room = {}) {
    const index_t n = g.particles();
    Real L[Dim], half_L[Dim];
    box.image_periods(L, half_L);
    const Real* xk[Dim];
    for (int k = 0; k < Dim; ++k) xk[k] = x.col(k).data();
    const Real* hb_all = h.data();
    bool tagged = false;
    if constexpr (requires { g.tagged(); }) tagged = g.tagged();
    auto tags_of = [&](index_t a) -> const std::uint8_t* {
        if constexpr (requires { g.tags(a); }) return g.tags(a);
        else return nullptr;
    };
    int threads = 1;
#pragma omp parallel
    {
        const detail::Team team = detail::team();
        const int nt = team.size, tid = team.rank;
#pragma omp single
        {
            threads = nt;
            if (ws.extras.size() < static_cast<std::size_t>(nt)) ws.extras.resize(static_cast<std::size_t>(nt));
            ws.in_room.assign(static_cast<std::size_t>(nt), 0);
        }
        auto& mine = ws.extras[static_cast<std::size_t>(tid)].value;
        mine.clear();
        const std::size_t share = room.size / static_cast<std::size_t>(nt);
        ExtraPair* const my_room = room.data + share * static_cast<std::size_t>(tid);
        std::size_t in_room = 0;
        auto keep = [&](list_index_t b, list_index_t a) {
            if (in_room < share) my_room[in_room++] = ExtraPair{b, a};
            else mine.push_back(ExtraPair{b, a});
        };
        std::vector<std::uint8_t> outside;  // untagged lists: per neighbour, 1 when a lies outside b's own kernel
        const index_t lo = n * tid / nt, hi = n * (tid + 1) / nt;
        for (index_t a = lo; a < hi; ++a) {
            const list_index_t* nb = g.begin(a);
            const std::size_t count = g.count(a);
            // The entries and tags of the row 4 ahead, towards L1: the rows are visited in index order but lie in
            // the pool in the density pass's order, so the hardware prefetcher loses the stream at each row
            // (scripts/ab-step.sh, neighbour phase 0.906 and 0.912 at 64^3, 0.915 at 32^3, 0.949 at 1000:1; 2 or 8
            // rows ahead 0.937 and 0.927; h_b prefetched as well 0.969)
            if (tagged && a + 4 < hi) {
                const list_index_t* nb_ahead = g.begin(a + 4);
                const std::size_t count_ahead = g.count(a + 4);
                const std::uint8_t* tags_ahead = tags_of(a + 4);
                for (std::size_t j = 0; j < count_ahead; j += 64 / sizeof(list_index_t))
                    __builtin_prefetch(nb_ahead + j);
                for (std::size_t j = 0; j < count_ahead; j += 64) __builtin_prefetch(tags_ahead + j);
            }
            Real xa[Dim];
            for (int k = 0; k < Dim; ++k) xa[k] = xk[k][a];
            auto outside_b = [&](list_index_t b) {  // the exact test: r2_ab as b's own density pass saw it
                Real r2 = 0;
                for (int k = 0; k < Dim; ++k) {
                    const Real dk = minimum_image_select(xk[k][b] - xa[k], L[k], half_L[k]);
                    r2 = add_square(r2, dk);
                }
                const Real hb = hb_all[b];
                return !(r2 < R * hb * R * hb);
            };
            if (tagged) {
                // r2_ab < (q8 + 1)/256 (R h_a)^2 (widened by 1e-9 against rounding): when that bound is below
                // (R h_b)^2, a is surely inside b's kernel and the exact test (positions gathered) is skipped
                const std::uint8_t* q8 = tags_of(a);
                const Real bound = R * hb_all[a] * R * hb_all[a] * (Real(1) + Real(1e-9)) / Real(256);
                for (std::size_t j = 0; j < count; j += 8) {  // 8 at a time, in increasing j
                    unsigned undecided = detail::tag_undecided(nb + j, q8 + j, std::min<std::size_t>(8, count - j),
                                                               hb_all, bound, R);
                    for (; undecided != 0; undecided &= undecided - 1) {  // a few per cent of the pairs
                        const list_index_t b = nb[j + static_cast<std::size_t>(std::countr_zero(undecided))];
                        if (outside_b(b)) keep(b, static_cast<list_index_t>(a));
                    }
                }
            } else {
                if (outside.size() < count) outside.resize(count);
                std::uint8_t* out = outside.data();
                SPMHD_IVDEP
                for (std::size_t j = 0; j < count; ++j) out[j] = outside_b(nb[j]) ? 1 : 0;
                for (std::size_t j = 0; j < count; ++j)  // usually none
                    if (out[j]) keep(nb[j], static_cast<list_index_t>(a));
            }
        }
        ws.in_room[static_cast<std::size_t>(tid)] = in_room;
    }
    // in thread order, each thread's pairs in increasing a (its room, then its vector): extra(b) in increasing a
    detail::fill_by_rows(extra, n, [&](auto&& f) {
        for (std::size_t t = 0; t < static_cast<std::size_t>(threads); ++t) {
            const ExtraPair* p = room.data + room.size / static_cast<std::size_t>(threads) * t;
            for (std::size_t k = 0; k < ws.in_room[t]; ++k) f(p[k]);
            for (const ExtraPair& e : ws.extras[t].value) f(e);
        }
    });
    if (room.size > 0)
        for (auto& v : ws.extras) std::vector<ExtraPair>().swap(v.value);
}

/// After the particles were permuted (as CsrAssembler::relabel: inverse[order[j]] = j): extra_pairs()' list renamed,
/// row inverse[b] the renamed row b, in increasing index, so that it is what extra_pairs() finds on the renamed gather
/// list and positions (the same pairs and the same exact test), without the search: O(n + pairs).  The pairs wait in
/// `room` where it holds them all (System: its idle step scratch), else in a vector of their own.
inline void relabel_extra_pairs(CsrList& extra, const list_index_t* inverse, PairRoom room = {}) {
    const index_t n = extra.particles();
    std::vector<ExtraPair> own;
    if (room.size < extra.pairs()) {
        own.resize(extra.pairs());
        room = PairRoom{own.data(), own.size()};
    }
    std::size_t k = 0;
    for (index_t b = 0; b < n; ++b)
        for (const list_index_t* c = extra.begin(b); c != extra.end(b); ++c)
            room.data[k++] = ExtraPair{inverse[b], inverse[*c]};
    detail::fill_by_rows(extra, n, [&](auto&& f) {
        for (std::size_t i = 0; i < k; ++i) f(room.data[i]);
    });
    for (index_t b = 0; b < n; ++b)  // (a row holds a few pairs at most)
        std::sort(extra.index.begin() + static_cast<std::ptrdiff_t>(extra.offset[static_cast<std::size_t>(b)]),
                  extra.index.begin() + static_cast<std::ptrdiff_t>(extra.offset[static_cast<std::size_t>(b) + 1]));
}

namespace detail {
/// out = g(a), then extra(a), for every a (g: a CsrList or CsrAssembler).
template <class List>
void concatenate(const List& g, const CsrList& extra, CsrList& out) {
    const index_t n = g.particles();
    out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for (index_t a = 0; a < n; ++a)
        out.offset[static_cast<std::size_t>(a) + 1] = out.offset[static_cast<std::size_t>(a)] + g.count(a) + extra.count(a);
    out.index.resize(out.offset.back());
#pragma omp parallel for schedule(static)
    for (index_t a = 0; a < n; ++a) {
        list_index_t* o = std::copy(g.begin(a), g.end(a), out.index.data() + out.offset[static_cast<std::size_t>(a)]);
        std::copy(extra.begin(a), extra.end(a), o);
    }
}
}  // namespace detail

/// A view of a symmetric list |r_ab| < R max(h_a, h_b) kept as two parts: the density pass's gather list (read in
/// place, not copied) and the extra pairs that complete it (extra_pairs).  The neighbours of a are gather(a), then
/// extra(a).  Valid while both parts live and are unchanged.
struct SymmetricList {
    const CsrAssembler* gather = nullptr;
    const CsrList* extra = nullptr;

    index_t particles() const noexcept { return gather->particles(); }
    std::size_t count(index_t a) const noexcept { return gather->count(a) + extra->count(a); }
    std::size_t pairs() const noexcept { return gather->pairs() + extra->pairs(); }
    /// a's neighbours as its two parts: gather(a), then extra(a).
    ListParts parts(index_t a) const noexcept {
        return {gather->begin(a), gather->count(a), extra->begin(a), extra->count(a)};
    }
    /// f(b) for every neighbour b of a, in the list's order.
    template <class F>
    void for_each(index_t a, F&& f) const {
        for (const list_index_t* it = gather->begin(a); it != gather->end(a); ++it) f(index_t(*it));
        for (const list_index_t* it = extra->begin(a); it != extra->end(a); ++it) f(index_t(*it));
    }
    /// The same list as one CsrList.
    CsrList flatten() const {
        CsrList l;
        detail::concatenate(*gather, *extra, l);
        return l;
    }
};

/// The symmetric list from the density pass's gather list as one CsrList: gather(a), then extra(a) (extra_pairs).
template <class List, int Dim, class Real>
void symmetric_from_gather(const List& g, const Box<Dim, Real>& box,
                           const Eigen::Array<Real, Eigen::Dynamic, Dim>& x,
                           const Eigen::Array<Real, Eigen::Dynamic, 1>& h, Real R, CsrList& out, ListWorkspace& ws) {
    CsrList extra;
    extra_pairs(g, box, x, h, R, extra, ws);
    detail::concatenate(g, extra, out);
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
