// SPDX-License-Identifier: MIT
// The Morton tree and the lists a step builds from it equal brute force: random and clustered (1000:1), open and
// periodic, 1D to 3D.  (1) every leaf box query returns a superset of the exact neighbours of every point in the box;
// (2) the density pass's gather list at the converged h, and its completion to the symmetric list, equal the
// brute-force lists at that h; (3) the tree is a partition of the particles into leaves of at most leaf_size;
// (4) its leaves hold leaf_size/2 .. leaf_size particles on a lattice not aligned with the box's halvings, and its groups
// are runs of whole leaves; (5) after the particles moved, a refreshed tree (no new build) still gives (1) and (2).
#include <catch2/catch.hpp>

#include <spmhd/hydro.hpp>
#include <spmhd/kernel.hpp>
#include <spmhd/neighbours.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

namespace {

template <int Dim>
spmhd::ParticleData<Dim, Dim> make_cloud(int n, bool clustered, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    spmhd::ParticleData<Dim, Dim> ps;
    ps.resize(n);
    const double rc = 0.5 * std::pow(0.5 / 1000.0, 1.0 / Dim);  // half the particles at 1000x the density
    for (int a = 0; a < n; ++a) {
        const bool dense = clustered && a % 2 == 0;
        for (int k = 0; k < Dim; ++k) {
            const double xk = dense ? 0.03 + rc * (2 * uni(rng) - 1) : uni(rng);  // straddles the periodic edge
            ps.x(a, k) = xk < 0 ? xk + 1 : xk;
        }
        ps.m[a] = 1.0 / n;
        ps.h[a] = 1.2 * std::pow(1.0 / n, 1.0 / Dim);
        ps.u[a] = 1;
    }
    return ps;
}

/// nx^3 particles at the cell centres of the unit cube, in lattice order (positions only).
spmhd::ParticleData<3, 3> cell_centred_lattice(int nx) {
    spmhd::ParticleData<3, 3> ps;
    ps.resize(nx * nx * nx);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < nx; ++j)
            for (int k = 0; k < nx; ++k) {
                const spmhd::index_t a = (i * nx + j) * nx + k;
                ps.x(a, 0) = (i + 0.5) / nx; ps.x(a, 1) = (j + 0.5) / nx; ps.x(a, 2) = (k + 0.5) / nx;
            }
    return ps;
}

template <int Dim>
std::set<std::pair<spmhd::index_t, spmhd::index_t>> pairs(const spmhd::neighbours::CsrList& l) {
    std::set<std::pair<spmhd::index_t, spmhd::index_t>> s;
    for (spmhd::index_t a = 0; a < l.particles(); ++a)
        for (auto it = l.begin(a); it != l.end(a); ++it) s.insert({a, spmhd::index_t(*it)});
    return s;
}

/// The particles within `radius` of any of the slots [first, last) (minimum image) that the tree's query of the box
/// [lo, hi] with that radius does not return.
template <int Dim>
std::size_t missed_by_query(const spmhd::neighbours::Tree<Dim>& tree, const spmhd::ParticleData<Dim, Dim>& ps,
                            const spmhd::Box<Dim>& box, std::size_t first, std::size_t last, const spmhd::Vec<Dim>& lo,
                            const spmhd::Vec<Dim>& hi, double radius) {
    std::set<spmhd::index_t> found;
    tree.for_each_cell(lo, hi, radius, [&](std::size_t f, std::size_t l, const auto&, const auto&) {
        for (std::size_t j = f; j < l; ++j) found.insert(tree.index_of(j));
    });
    std::size_t missing = 0;
    for (std::size_t j = first; j < last; ++j) {
        const spmhd::index_t a = tree.index_of(j);
        for (spmhd::index_t b = 0; b < ps.size(); ++b) {
            spmhd::Vec<Dim> d = ps.pos(a) - ps.pos(b);
            box.minimum_image(d);
            if (d.norm() < radius && !found.count(b)) ++missing;
        }
    }
    return missing;
}

template <int Dim>
void check(bool periodic, bool clustered) {
    const int n = Dim == 1 ? 300 : Dim == 2 ? 700 : 1500;
    auto ps = make_cloud<Dim>(n, clustered, 11u + Dim);
    const auto box = periodic ? spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones())
                              : spmhd::Box<Dim>::open(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones());
    using K = spmhd::kernel::CubicSpline;
    const double R = K::support;
    spmhd::neighbours::Tree<Dim> tree;
    tree.build(box, ps.x, 8);

    // (3) a partition into small leaves, in slot order
    std::vector<int> seen(static_cast<std::size_t>(n), 0);
    std::size_t next = 0;
    for (spmhd::index_t c = 0; c < tree.cell_count(); ++c) {
        REQUIRE(tree.cell_begin(c) == next);
        next = tree.cell_end(c);
        CHECK(tree.cell_end(c) - tree.cell_begin(c) <= 8);
        for (std::size_t j = tree.cell_begin(c); j < tree.cell_end(c); ++j) {
            ++seen[static_cast<std::size_t>(tree.index_of(j))];
            CHECK(tree.sorted_x(0)[j] == ps.x(tree.index_of(j), 0));
        }
    }
    CHECK(next == static_cast<std::size_t>(n));
    CHECK(std::count(seen.begin(), seen.end(), 1) == n);

    // (2) the density pass's lists (h converged by it) against brute force at that h
    spmhd::neighbours::CsrList gather, sym;
    spmhd::neighbours::ListWorkspace ws;
    spmhd::hydro::compute_density<K>(box, ps, tree, 1.2, 1e-8, 60, false, &gather);
    CHECK(pairs<Dim>(gather) == pairs<Dim>(spmhd::neighbours::brute_force(box, ps.x, ps.h, R, spmhd::neighbours::gather)));
    spmhd::neighbours::symmetric_from_gather(gather, box, ps.x, ps.h, R, sym, ws);
    const auto sym_exact = spmhd::neighbours::brute_force(box, ps.x, ps.h, R, spmhd::neighbours::symmetric);
    CHECK(pairs<Dim>(sym) == pairs<Dim>(sym_exact));
    CHECK(sym.pairs() == sym_exact.pairs());  // no duplicates
    spmhd::neighbours::symmetric_from_gather(gather, box, ps.x, ps.h, R, sym, ws);  // reused workspace
    CHECK(pairs<Dim>(sym) == pairs<Dim>(sym_exact));
    // as System keeps it: the assembler's gather list read in place plus the extra pairs
    spmhd::neighbours::CsrAssembler assembler;
    spmhd::neighbours::CsrList extra;
    spmhd::hydro::compute_density<K>(box, ps, tree, 1.2, 1e-8, 60, false, nullptr, &assembler);
    spmhd::neighbours::extra_pairs(assembler, box, ps.x, ps.h, R, extra, ws);
    const spmhd::neighbours::SymmetricList view{&assembler, &extra};
    const auto flat = view.flatten();
    CHECK(pairs<Dim>(flat) == pairs<Dim>(sym_exact));
    CHECK(view.pairs() == sym_exact.pairs());

    // (1) a query box around each leaf returns every particle within the radius of every point of it
    std::size_t missing = 0;
    for (spmhd::index_t c = 0; c < tree.cell_count(); ++c) {
        spmhd::Vec<Dim> lo = spmhd::Vec<Dim>::Constant(1e300), hi = -lo;
        for (std::size_t j = tree.cell_begin(c); j < tree.cell_end(c); ++j) {
            lo = lo.cwiseMin(ps.pos(tree.index_of(j)));
            hi = hi.cwiseMax(ps.pos(tree.index_of(j)));
        }
        double hmax = 0;
        for (std::size_t j = tree.cell_begin(c); j < tree.cell_end(c); ++j) hmax = std::max(hmax, ps.h[tree.index_of(j)]);
        const double radius = std::min(R * hmax, 0.49);
        missing += missed_by_query(tree, ps, box, tree.cell_begin(c), tree.cell_end(c), lo, hi, radius);
    }
    CHECK(missing == 0);
}

/// (5) A refreshed tree (Tree::refresh: the particles moved since the build, some across the periodic boundary) and
/// the density pass's kept cluster walks (hydro::KeptClusterRuns): the leaf queries still return every particle within
/// reach, and the lists still equal brute force.
template <int Dim>
void check_refreshed(bool periodic, bool clustered) {
    const int n = Dim == 1 ? 300 : Dim == 2 ? 700 : 1500;
    auto ps = make_cloud<Dim>(n, clustered, 23u + Dim);
    const auto box = periodic ? spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones())
                              : spmhd::Box<Dim>::open(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones());
    using K = spmhd::kernel::CubicSpline;
    const double R = K::support;
    spmhd::neighbours::Tree<Dim> tree;
    CHECK_FALSE(tree.refresh(ps.x, 1.0));  // no build yet
    tree.build(box, ps.x, 8);
    spmhd::hydro::compute_density<K>(box, ps, tree, 1.2, 1e-8, 60);  // (the converged h)
    std::mt19937_64 rng(5u + Dim);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    spmhd::hydro::KeptClusterRuns<Dim, double> kept;
    double moved = 0;  // the sum of each refresh's largest move
    std::size_t reused = 0;
    for (int pass = 0; pass < 4; ++pass) {
        // every particle moved by up to 0.2 h per direction, then twice by 0.02 h (so that the kept walks serve),
        // then by 0.8 h (further than their skin and their leaves' slack: each cluster walks again)
        const double step = pass == 0 ? 0.2 : pass < 3 ? 0.02 : 0.8;
        double largest = 0;
        for (spmhd::index_t a = 0; a < n; ++a) {
            double d2 = 0;
            for (int k = 0; k < Dim; ++k) {
                double d = step * ps.h[a] * uni(rng);
                const double xk = ps.x(a, k) + d;
                if (periodic) ps.x(a, k) = box.wrap(k, xk);
                else if (xk >= 0 && xk <= 1) ps.x(a, k) = xk;
                else d = 0;
                d2 += d * d;
            }
            largest = std::max(largest, std::sqrt(d2));
        }
        moved += largest;
        REQUIRE(tree.refresh(ps.x, 1.0));
        CHECK(tree.displacement() >= moved * (1 - 1e-9));
        CHECK(tree.displacement() <= moved * (1 + 1e-9));
        std::size_t stale = 0;
        for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j)
            for (int k = 0; k < Dim; ++k) stale += tree.sorted_x(k)[j] != ps.x(tree.index_of(j), k);
        CHECK(stale == 0);

        // (1) a query box around each leaf's particles (where they are now) returns every particle within reach
        std::size_t missing = 0;
        for (spmhd::index_t c = 0; c < tree.cell_count(); ++c) {
            const std::size_t first = tree.cell_begin(c), last = tree.cell_end(c);
            const spmhd::Vec<Dim> x0 = ps.pos(tree.index_of(first));
            spmhd::Vec<Dim> lo = x0, hi = x0;  // (around x0, in coordinates continued across the periodic boundary)
            double hmax = 0;
            for (std::size_t j = first; j < last; ++j) {
                spmhd::Vec<Dim> d = ps.pos(tree.index_of(j)) - x0;
                box.minimum_image(d);
                lo = lo.cwiseMin(x0 + d), hi = hi.cwiseMax(x0 + d);
                hmax = std::max(hmax, ps.h[tree.index_of(j)]);
            }
            missing += missed_by_query(tree, ps, box, first, last, lo, hi, std::min(R * hmax, 0.3));
        }
        CHECK(missing == 0);

        // (2) the density pass over the refreshed tree, its cluster walks kept from pass to pass, against brute force
        spmhd::neighbours::CsrList gather, sym;
        spmhd::neighbours::ListWorkspace ws;
        spmhd::hydro::compute_density<K>(box, ps, tree, 1.2, 1e-8, 60, false, &gather, nullptr, &kept);
        CHECK(pairs<Dim>(gather) ==
              pairs<Dim>(spmhd::neighbours::brute_force(box, ps.x, ps.h, R, spmhd::neighbours::gather)));
        spmhd::neighbours::symmetric_from_gather(gather, box, ps.x, ps.h, R, sym, ws);
        CHECK(pairs<Dim>(sym) ==
              pairs<Dim>(spmhd::neighbours::brute_force(box, ps.x, ps.h, R, spmhd::neighbours::symmetric)));
        if (pass < 3)
            for (const auto& c : kept.clusters) reused += c.radius >= 0 && c.displacement < tree.displacement();
    }
    CHECK(reused > 0);  // (some clusters' walks served more than one pass)
    CHECK_FALSE(tree.refresh(ps.x, 0.5 * tree.displacement()));  // beyond the limit: to be built again
    auto fewer = make_cloud<Dim>(n / 2, clustered, 29u);
    CHECK_FALSE(tree.refresh(fewer.x, 1.0));  // another number of particles
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("a refreshed tree's walks and the density pass's kept walks still equal brute force",
                       "[neighbours][tree]", ((int Dim), Dim), 1, 2, 3) {
    SECTION("random, open") { check_refreshed<Dim>(false, false); }
    SECTION("random, periodic") { check_refreshed<Dim>(true, false); }
    SECTION("clustered 1000:1, open") { check_refreshed<Dim>(false, true); }
    SECTION("clustered 1000:1, periodic") { check_refreshed<Dim>(true, true); }
}

TEMPLATE_TEST_CASE_SIG("the Morton tree's leaves and lists equal brute force", "[neighbours][tree]", ((int Dim), Dim),
                       1, 2, 3) {
    SECTION("random, open") { check<Dim>(false, false); }
    SECTION("random, periodic") { check<Dim>(true, false); }
    SECTION("clustered 1000:1, open") { check<Dim>(false, true); }
    SECTION("clustered 1000:1, periodic") { check<Dim>(true, true); }
}

TEST_CASE("Tree: nearly sorted input (the sort from the last order) gives the slot order of the radix sort", "[neighbours][tree]") {
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    auto ps = make_cloud<3>(3000, true, 17);
    spmhd::neighbours::Tree<3> radix;  // random order: far too many moves for the local sort, so radix passes
    radix.build(box, ps.x);
    spmhd::ParticleData<3, 3> sorted = ps;
    sorted.permute(radix.order());
    // a few particles out of place (as after a step): swap 30 random pairs of neighbours along the curve
    std::mt19937_64 rng(3);
    std::uniform_int_distribution<spmhd::index_t> pick(0, sorted.size() - 40);
    std::vector<spmhd::index_t> where(static_cast<std::size_t>(sorted.size()));
    for (spmhd::index_t j = 0; j < sorted.size(); ++j) where[static_cast<std::size_t>(j)] = j;
    for (int s = 0; s < 30; ++s) {
        const spmhd::index_t i = pick(rng), j = i + 1 + pick(rng) % 37;
        std::swap(where[static_cast<std::size_t>(i)], where[static_cast<std::size_t>(j)]);
    }
    sorted.permute(where.data());
    spmhd::neighbours::Tree<3> nearly;
    nearly.build(box, sorted.x);
    for (std::size_t j = 0; j < static_cast<std::size_t>(ps.size()); ++j)
        for (int k = 0; k < 3; ++k) REQUIRE(nearly.sorted_x(k)[j] == radix.sorted_x(k)[j]);
    REQUIRE(nearly.cell_count() == radix.cell_count());
}

TEST_CASE("Tree: a rebuild after the particles moved, a few far along the curve, gives the order of a fresh build",
          "[neighbours][tree]") {
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    auto ps = make_cloud<3>(4000, false, 23);  // random memory order
    spmhd::neighbours::Tree<3> tree;
    tree.build(box, ps.x);
    REQUIRE(tree.sorted_by_radix());
    // every particle moves by up to 1/100 of the mean spacing; 40 cross the mid-planes (far along the curve),
    // both ways
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const double step = 0.01 / std::cbrt(4000.0);
    for (spmhd::index_t a = 0; a < ps.size(); ++a)
        for (int k = 0; k < 3; ++k) ps.x(a, k) = box.wrap(k, ps.x(a, k) + step * uni(rng));
    for (spmhd::index_t a = 0; a < 40; ++a) {
        const int k = int(a % 3);
        ps.x(a * 97, k) = box.wrap(k, ps.x(a * 97, k) + (a % 2 ? 0.5 : -0.5));
    }
    tree.build(box, ps.x);
    spmhd::neighbours::Tree<3> fresh;  // from the random memory order: radix passes
    fresh.build(box, ps.x);
    REQUIRE(fresh.sorted_by_radix());
    CHECK_FALSE(tree.sorted_by_radix());
    CHECK(tree.far_movers() >= 20);  // the crossers (some of them belong further back, others further ahead)
    CHECK(tree.far_movers() <= 200);
    for (std::size_t j = 0; j < static_cast<std::size_t>(ps.size()); ++j) REQUIRE(tree.index_of(j) == fresh.index_of(j));
    REQUIRE(tree.cell_count() == fresh.cell_count());
    REQUIRE(tree.group_count() == fresh.group_count());
}

TEST_CASE("Tree: leaves hold leaf_size/2 .. leaf_size particles whatever the lattice's alignment; the density pass's "
          "groups are runs of whole leaves", "[neighbours][tree]") {
    // a 20^3 lattice does not align with the halvings of the box: octant splits alone would leave ~3.5 particles in
    // most leaves; a 16^3 lattice aligns (2x2x2 leaves)
    const int leaf = 16;
    for (const int nx : {20, 16}) {
        const auto ps = cell_centred_lattice(nx);
        const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
        spmhd::neighbours::Tree<3> tree;
        tree.build(box, ps.x, leaf);
        std::set<std::size_t> leaf_starts;
        for (spmhd::index_t c = 0; c < tree.cell_count(); ++c) {
            leaf_starts.insert(tree.cell_begin(c));
            REQUIRE(tree.cell_end(c) - tree.cell_begin(c) <= std::size_t(leaf));
        }
        std::size_t next = 0;
        for (spmhd::index_t g = 0; g < tree.group_count(); ++g) {
            REQUIRE(tree.group_begin(g) == next);                  // a partition of the slots, in order,
            REQUIRE(leaf_starts.count(tree.group_begin(g)) == 1);  // into whole leaves,
            REQUIRE(tree.group_end(g) - tree.group_begin(g) <= std::size_t(leaf));  // no larger than a leaf may be
            next = tree.group_end(g);
        }
        REQUIRE(next == static_cast<std::size_t>(ps.size()));
        const double per_leaf = double(ps.size()) / double(tree.cell_count());
        const double per_group = double(ps.size()) / double(tree.group_count());
        INFO(nx << "^3: particles per leaf " << per_leaf << ", per group " << per_group);
        CHECK(per_leaf >= 0.5 * leaf);  // 8 at 16^3; 11.8 at 20^3 (3.5 with octant splits only)
        CHECK(per_group >= per_leaf);
    }
}

TEST_CASE("Tree: clusters are runs of whole groups in order, of at most cluster_size particles when they hold several",
          "[neighbours][tree]") {
    for (const int nx : {16, 20}) {
        const auto ps = cell_centred_lattice(nx);
        const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
        spmhd::neighbours::Tree<3> tree;
        tree.build(box, ps.x, 16);
        REQUIRE(tree.cluster_size() == 128);
        spmhd::index_t next = 0;
        std::size_t shared = 0;  // groups in clusters of several
        for (spmhd::index_t k = 0; k < tree.cluster_count(); ++k) {
            const spmhd::index_t g0 = tree.cluster_group_begin(k), g1 = tree.cluster_group_end(k);
            REQUIRE(g0 == next);
            REQUIRE(g1 > g0);
            if (g1 - g0 > 1) {
                REQUIRE(tree.group_end(g1 - 1) - tree.group_begin(g0) <= tree.cluster_size());
                shared += std::size_t(g1 - g0);
            }
            next = g1;
        }
        REQUIRE(next == tree.group_count());
        INFO(nx << "^3: " << tree.cluster_count() << " clusters of " << tree.group_count() << " groups");
        if (nx == 16) CHECK(tree.cluster_count() * 8 == tree.group_count());  // 4x4x4 blocks of eight 2x2x2 leaves
        CHECK(double(shared) >= 0.5 * double(tree.group_count()));             // most groups share their cluster's walk
    }
}

namespace {
/// Morton order by a plain bit loop: cell coordinate c_d = floor(x_d 2^bits) in the periodic unit box, bit b of c_d
/// at bit Dim b + d of the key; ties in index order.
template <int Dim>
std::vector<spmhd::index_t> reference_morton_order(const Eigen::Array<double, Eigen::Dynamic, Dim>& x) {
    constexpr int bits = spmhd::neighbours::Tree<Dim>::bits;
    std::vector<std::pair<std::uint64_t, spmhd::index_t>> keyed;
    for (spmhd::index_t i = 0; i < x.rows(); ++i) {
        std::uint64_t key = 0;
        for (int d = 0; d < Dim; ++d) {
            const auto c = static_cast<std::uint64_t>(std::ldexp(x(i, d), bits));
            for (int b = 0; b < bits; ++b) key |= ((c >> b) & 1u) << (Dim * b + d);
        }
        keyed.emplace_back(key, i);
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<spmhd::index_t> order;
    for (const auto& [key, i] : keyed) order.push_back(i);
    return order;
}

template <int Dim>
void check_morton_order() {
    std::mt19937_64 rng(17 + Dim);
    std::uniform_real_distribution<double> uni(0, 1);
    Eigen::Array<double, Eigen::Dynamic, Dim> x(3000, Dim);
    for (spmhd::index_t i = 0; i < x.rows(); ++i)
        for (int d = 0; d < Dim; ++d) x(i, d) = uni(rng);
    const auto box = spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones());
    spmhd::neighbours::Tree<Dim> tree;
    tree.build(box, x);
    const auto expected = reference_morton_order<Dim>(x);
    for (std::size_t j = 0; j < expected.size(); ++j) REQUIRE(tree.index_of(j) == expected[j]);
}
}  // namespace

TEST_CASE("Tree: slots follow the Morton curve of the key grid (bit-loop reference), 1D to 3D", "[neighbours][tree]") {
    check_morton_order<1>();
    check_morton_order<2>();
    check_morton_order<3>();
}
