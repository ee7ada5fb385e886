// SPDX-License-Identifier: MIT
// Neighbour lists from the cell grid equal brute force: random and clustered (1000:1), open and periodic; the
// assembler of the density pass's lists; the tag test of extra_pairs.
#include <catch2/catch.hpp>

#include <spmhd/neighbours.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

template <int Dim>
struct Cloud {
    spmhd::Box<Dim> box;
    Eigen::Array<double, Eigen::Dynamic, Dim> x;
    Eigen::Array<double, Eigen::Dynamic, 1> h;
};

/// n particles in [0,1]^d; if clustered, half of them in a ball of radius r_c with h scaled so that the
/// number density contrast is 1000:1 (h ~ n^(-1/d)).
template <int Dim>
Cloud<Dim> make_cloud(int n, bool periodic, bool clustered, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    Cloud<Dim> c;
    c.box = periodic ? spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones())
                     : spmhd::Box<Dim>::open(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones());
    c.x.resize(n, Dim);
    c.h.resize(n);
    const double h_sparse = 1.2 * std::pow(1.0 / n, 1.0 / Dim) * 1.5;
    const double h_dense = h_sparse / std::pow(1000.0, 1.0 / Dim);
    const double rc = 0.5 * std::pow(0.5 / 1000.0, 1.0 / Dim);  // half the particles at 1000x the density
    const spmhd::Vec<Dim> centre = spmhd::Vec<Dim>::Constant(periodic ? 0.02 : 0.5);  // straddles the periodic edge
    for (int a = 0; a < n; ++a) {
        const bool dense = clustered && a % 2 == 0;
        for (int k = 0; k < Dim; ++k) {
            double xk = dense ? centre[k] + rc * (2 * uni(rng) - 1) : uni(rng);
            if (periodic) xk = c.box.wrap(k, xk);
            c.x(a, k) = std::clamp(xk, 0.0, std::nextafter(1.0, 0.0));
        }
        c.h[a] = (dense ? h_dense : h_sparse) * (0.8 + 0.4 * uni(rng));
    }
    return c;
}

template <class Mode, int Dim>
void compare(const Cloud<Dim>& c, double R, Mode mode) {
    spmhd::neighbours::CellGrid<Dim> grid;
    grid.build(c.box, c.x, R * c.h.maxCoeff());
    const auto fast = spmhd::neighbours::build(grid, c.box, c.x, c.h, R, mode);
    const auto slow = spmhd::neighbours::brute_force(c.box, c.x, c.h, R, mode);
    REQUIRE(fast.particles() == slow.particles());
    std::size_t mismatches = 0;
    for (spmhd::index_t a = 0; a < fast.particles(); ++a) {
        std::set<spmhd::index_t> s1(fast.begin(a), fast.end(a)), s2(slow.begin(a), slow.end(a));
        if (s1 != s2 || s1.size() != fast.count(a)) ++mismatches;  // also: no duplicates in the fast list
    }
    CHECK(mismatches == 0);
    CHECK(fast.pairs() == slow.pairs());
    CHECK(slow.pairs() > 0);
}

template <int Dim>
void all_modes(bool periodic, bool clustered) {
    const int n = Dim == 1 ? 400 : Dim == 2 ? 800 : 1200;
    const auto c = make_cloud<Dim>(n, periodic, clustered, 17u + Dim);
    compare(c, 2.0, spmhd::neighbours::gather);
    compare(c, 2.0, spmhd::neighbours::scatter);
    compare(c, 2.0, spmhd::neighbours::symmetric);
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("cell-grid neighbour lists equal brute force", "[neighbours]", ((int Dim), Dim), 1, 2, 3) {
    SECTION("random, open") { all_modes<Dim>(false, false); }
    SECTION("random, periodic") { all_modes<Dim>(true, false); }
    SECTION("clustered 1000:1, open") { all_modes<Dim>(false, true); }
    SECTION("clustered 1000:1, periodic") { all_modes<Dim>(true, true); }
}

TEST_CASE("scatter is the transpose of gather, symmetric their union", "[neighbours]") {
    const auto c = make_cloud<2>(600, true, true, 5u);
    const auto g = spmhd::neighbours::brute_force(c.box, c.x, c.h, 2.0, spmhd::neighbours::gather);
    const auto s = spmhd::neighbours::brute_force(c.box, c.x, c.h, 2.0, spmhd::neighbours::scatter);
    const auto y = spmhd::neighbours::brute_force(c.box, c.x, c.h, 2.0, spmhd::neighbours::symmetric);
    std::set<std::pair<spmhd::index_t, spmhd::index_t>> gt, st, yt;
    for (spmhd::index_t a = 0; a < g.particles(); ++a) {
        for (auto it = g.begin(a); it != g.end(a); ++it) gt.insert({*it, a});  // transposed
        for (auto it = s.begin(a); it != s.end(a); ++it) st.insert({a, *it});
        for (auto it = y.begin(a); it != y.end(a); ++it) yt.insert({a, *it});
    }
    CHECK(gt == st);
    std::set<std::pair<spmhd::index_t, spmhd::index_t>> u = st;
    for (spmhd::index_t a = 0; a < g.particles(); ++a)
        for (auto it = g.begin(a); it != g.end(a); ++it) u.insert({a, *it});
    CHECK(u == yt);
}

TEST_CASE("a kernel wider than half a periodic box is refused", "[neighbours]") {
    auto c = make_cloud<2>(50, true, false, 3u);
    c.h.setConstant(0.3);  // 2h = 0.6 > L/2
    spmhd::neighbours::CellGrid<2> grid;
    grid.build(c.box, c.x, 0.6);
    CHECK_THROWS_WITH(spmhd::neighbours::build(grid, c.box, c.x, c.h, 2.0, spmhd::neighbours::symmetric),
                      Catch::Contains("exceeds half the periodic box"));
}

TEST_CASE("CsrAssembler keeps the sets the threads write, whatever their sizes and schedule", "[neighbours]") {
    // sets of 0 to 200 entries, one longer than a block, written by 1 and by up to 4 threads (no more than reset()
    // prepares for) with a dynamic schedule (so that the threads' shares and block boundaries differ), again and
    // again with the same assembler (blocks reused; between two passes, sets of at most 2 entries, after which
    // reset() gives blocks back): every set, its tags, the pair count and the copied list are as written
    using spmhd::neighbours::CsrAssembler;
    using spmhd::neighbours::list_index_t;
    const spmhd::index_t n = 3000;
    const std::size_t long_set = CsrAssembler::block_entries + 5;
    bool small = false;
    auto size_of = [&](spmhd::index_t a) -> std::size_t {
        return small ? std::size_t(a % 3) : a == 1234 ? long_set : std::size_t(a * 37 % 201);
    };
    auto entry = [&](spmhd::index_t a, std::size_t j) { return list_index_t((std::size_t(a) * 7 + j) % std::size_t(n)); };
    CsrAssembler assembler;
    int most_threads = 1;
#ifdef _OPENMP
    most_threads = std::min(4, omp_get_max_threads());
#endif
    for (const int pass : {0, 1, 2, 3, 4, 5}) {
        const int threads = pass % 2 == 0 ? 1 : most_threads;
        small = pass == 3;
        std::size_t total = 0;
        for (spmhd::index_t a = 0; a < n; ++a) total += size_of(a);
        assembler.reset(n);
#pragma omp parallel for schedule(dynamic, 7) num_threads(threads)
        for (spmhd::index_t a = 0; a < n; ++a) {
            const std::size_t count = size_of(a);
            const CsrAssembler::Room room = assembler.room(count + 8);
            for (std::size_t j = 0; j < count + 8; ++j)  // (room for 8 more, as a compaction's slack writes)
                room.index[j] = j < count ? entry(a, j) : list_index_t(0), room.tags[j] = std::uint8_t(j % 256);
            assembler.record(a, count);
        }
        REQUIRE(assembler.pairs() == total);
        REQUIRE(assembler.tagged());
        bool same = true;
        for (spmhd::index_t a = 0; a < n; ++a) {
            same = same && assembler.count(a) == size_of(a);
            for (std::size_t j = 0; j < size_of(a); ++j)
                same = same && assembler.begin(a)[j] == entry(a, j) && assembler.tags(a)[j] == std::uint8_t(j % 256);
        }
        CHECK(same);
        const spmhd::neighbours::CsrList list = assembler.finish();
        REQUIRE(list.pairs() == total);
        bool copied = true;
        for (spmhd::index_t a = 0; a < n; ++a)
            copied = copied && std::equal(list.begin(a), list.end(a), assembler.begin(a), assembler.end(a));
        CHECK(copied);
    }
}

TEST_CASE("a copy of a CsrAssembler holds its own sets", "[neighbours]") {
    // the copy's sets are copies: writing other sets into the original (its blocks reused) leaves the copy's alone,
    // and a copy assigned over another, and moves, keep every set and tag
    using spmhd::neighbours::CsrAssembler;
    using spmhd::neighbours::list_index_t;
    const spmhd::index_t n = 2000;
    auto write = [&](CsrAssembler& assembler, int salt) {
        assembler.reset(n);
        for (spmhd::index_t a = 0; a < n; ++a) {
            const std::size_t count = std::size_t((a * 13 + salt) % 97);
            const CsrAssembler::Room room = assembler.room(count);
            for (std::size_t j = 0; j < count; ++j)
                room.index[j] = list_index_t((a + j + std::size_t(salt)) % n), room.tags[j] = std::uint8_t(j + salt);
            assembler.record(a, count);
        }
    };
    auto holds = [&](const CsrAssembler& assembler, int salt) {
        bool same = assembler.particles() == n;
        for (spmhd::index_t a = 0; same && a < n; ++a) {
            const std::size_t count = std::size_t((a * 13 + salt) % 97);
            same = assembler.count(a) == count;
            for (std::size_t j = 0; same && j < count; ++j)
                same = assembler.begin(a)[j] == list_index_t((a + j + std::size_t(salt)) % n) &&
                       assembler.tags(a)[j] == std::uint8_t(j + salt);
        }
        return same;
    };
    CsrAssembler original;
    write(original, 1);
    const CsrAssembler copy = original;
    CsrAssembler assigned;
    write(assigned, 5);
    assigned = original;
    write(original, 2);  // the original's blocks rewritten
    CHECK(holds(original, 2));
    CHECK(holds(copy, 1));
    CHECK(holds(assigned, 1));
    CHECK(copy.pairs() == assigned.pairs());
    CsrAssembler moved = std::move(assigned);
    CHECK(holds(moved, 1));
    original.reset(n);  // a copy taken between reset() and the new sets has no sets from before
    const CsrAssembler early = original;
    bool empty = true;
    for (spmhd::index_t a = 0; a < n; ++a) empty = empty && early.count(a) == 0;
    CHECK(empty);
}

TEST_CASE("tag_undecided flags exactly the neighbours whose tag cannot place a inside b's kernel", "[neighbours]") {
    // extra_pairs' first test of a pair, 8 neighbours at a time (vectorised where the target has AVX-512: this test
    // is built for the machine it runs on, tests/CMakeLists.txt), against its definition one neighbour at a time:
    // bit i set unless (q8_i + 1) bound < (R h_b)^2.  Tags and h_b spread across the threshold, every length 0..8.
    using spmhd::neighbours::list_index_t;
    std::mt19937_64 rng(23);
    std::uniform_int_distribution<int> tag(0, 255);
    std::uniform_real_distribution<double> spread(0.5, 1.5);
    const double R = 2.0, ha = 0.1;
    const double bound = R * ha * R * ha * (1.0 + 1e-9) / 256.0;
    std::vector<double> h(64);
    for (auto& v : h) v = ha * spread(rng);
    std::size_t flagged = 0, total = 0;
    for (int trial = 0; trial < 200; ++trial) {
        for (std::size_t len = 0; len <= 8; ++len) {
            std::vector<list_index_t> nb(8);
            std::vector<std::uint8_t> q8(8);
            for (std::size_t i = 0; i < 8; ++i) nb[i] = list_index_t(rng() % h.size()), q8[i] = std::uint8_t(tag(rng));
            unsigned want = 0;
            for (std::size_t i = 0; i < len; ++i) {
                const double hb = h[nb[i]];
                if (!((double(q8[i]) + 1.0) * bound < R * hb * R * hb)) want |= 1u << i;
            }
            const unsigned got = spmhd::neighbours::detail::tag_undecided(nb.data(), q8.data(), len, h.data(), bound, R);
            REQUIRE(got == want);
            flagged += std::size_t(std::popcount(got));
            total += len;
        }
    }
    CHECK(flagged > total / 10);  // both outcomes are common
    CHECK(flagged < total - total / 10);
}

namespace {
/// A clustered 3D cloud (1000:1: many pairs that only the wider kernel reaches, R = 2), its gather list (brute force)
/// and its extra pairs.
struct ExtraCase {
    Cloud<3> c;
    spmhd::neighbours::CsrList g, extra;
};
ExtraCase extra_case(unsigned seed, spmhd::neighbours::ListWorkspace& ws) {
    ExtraCase e{make_cloud<3>(1500, true, true, seed), {}, {}};
    e.g = spmhd::neighbours::brute_force(e.c.box, e.c.x, e.c.h, 2.0, spmhd::neighbours::gather);
    spmhd::neighbours::extra_pairs(e.g, e.c.box, e.c.x, e.c.h, 2.0, e.extra, ws);
    return e;
}
}  // namespace

TEST_CASE("extra pairs renamed after a permutation are those extra_pairs finds on the permuted particles",
          "[neighbours]") {
    const double R = 2.0;
    spmhd::neighbours::ListWorkspace ws;
    auto [c, g, extra] = extra_case(11u, ws);
    REQUIRE(extra.pairs() > 100);
    // a random permutation: particle j becomes the one order[j] was
    const spmhd::index_t n = g.particles();
    std::vector<spmhd::index_t> order(static_cast<std::size_t>(n));
    for (spmhd::index_t j = 0; j < n; ++j) order[std::size_t(j)] = j;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(29u));
    std::vector<spmhd::neighbours::list_index_t> inverse(order.size());
    for (std::size_t j = 0; j < order.size(); ++j)
        inverse[std::size_t(order[j])] = static_cast<spmhd::neighbours::list_index_t>(j);
    auto permuted = c;
    spmhd::neighbours::CsrList renamed;  // the gather list renamed: row j the row order[j] had, entries inverse[b]
    for (spmhd::index_t j = 0; j < n; ++j) {
        const spmhd::index_t from = order[std::size_t(j)];
        permuted.x.row(j) = c.x.row(from);
        permuted.h[j] = c.h[from];
        for (auto it = g.begin(from); it != g.end(from); ++it)
            renamed.index.push_back(inverse[*it]);
        renamed.offset.push_back(renamed.index.size());
    }
    spmhd::neighbours::CsrList found;
    spmhd::neighbours::extra_pairs(renamed, permuted.box, permuted.x, permuted.h, R, found, ws);
    SECTION("the pairs in a room of their own") { spmhd::neighbours::relabel_extra_pairs(extra, inverse.data()); }
    SECTION("the pairs in the caller's room") {
        std::vector<spmhd::neighbours::ExtraPair> room(extra.pairs());
        spmhd::neighbours::relabel_extra_pairs(extra, inverse.data(), {room.data(), room.size()});
    }
    CHECK(extra.offset == found.offset);
    CHECK(extra.index == found.index);  // each row in increasing new index, as extra_pairs orders them
}

TEST_CASE("extra_pairs finds the same list whether its pairs wait in a room, partly in one or in its vectors",
          "[neighbours]") {
    const double R = 2.0;
    spmhd::neighbours::ListWorkspace ws;
    const auto [c, g, plain] = extra_case(13u, ws);
    REQUIRE(plain.pairs() > 100);
    // the symmetric list's definition: extra(a) = {c : a in gather(c), c not in gather(a)}, in increasing c
    const auto s = spmhd::neighbours::brute_force(c.box, c.x, c.h, R, spmhd::neighbours::symmetric);
    std::size_t wrong = 0;
    for (spmhd::index_t a = 0; a < g.particles(); ++a) {
        std::set<spmhd::index_t> mine(g.begin(a), g.end(a)), all(s.begin(a), s.end(a));
        mine.insert(plain.begin(a), plain.end(a));
        if (mine != all || mine.size() != g.count(a) + plain.count(a) || !std::is_sorted(plain.begin(a), plain.end(a)))
            ++wrong;
    }
    CHECK(wrong == 0);
    for (std::size_t size : {plain.pairs() + 7, plain.pairs() / 3, std::size_t(1)}) {
        std::vector<spmhd::neighbours::ExtraPair> room(size);
        spmhd::neighbours::CsrList with_room;
        spmhd::neighbours::extra_pairs(g, c.box, c.x, c.h, R, with_room, ws, {room.data(), room.size()});
        CHECK(with_room.offset == plain.offset);
        CHECK(with_room.index == plain.index);
        for (const auto& v : ws.extras) CHECK(v.value.capacity() == 0);  // given back
    }
}
