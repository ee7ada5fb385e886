// SPDX-License-Identifier: MIT
// The h-rho solve: rho = sum m W(h) with h = hfact (m/rho)^(1/d), Omega, and the bounded-iteration error.
#include <catch2/catch.hpp>

#include "support/periodic_lattice.hpp"

#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace {
template <int Dim>
using Gas = spmhd::Hydro<Dim, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;

template <int Dim>
auto still(const spmhd::Vec<Dim>&) { return spmhd::Vec<Dim>::Zero().eval(); }
}  // namespace

TEMPLATE_TEST_CASE_SIG("density and h are consistent and solve the summation", "[density]", ((int Dim), Dim), 1, 2, 3) {
    const int nx = Dim == 1 ? 64 : Dim == 2 ? 24 : 10;
    auto sys = spmhd::test::periodic_lattice(Gas<Dim>{}, nx, 0.3, still<Dim>, [](const auto&) { return 1.0; });
    const auto& ps = sys.particles();
    const auto& box = sys.box();
    const double hfact = sys.physics().hfact;
    double worst_sum = 0, worst_h = 0, worst_omega = 0;
    spmhd::index_t neighbours = 0;  // pairs r_ab < R h_a, b != a
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        double sum = 0, dsum = 0;
        for (spmhd::index_t b = 0; b < ps.size(); ++b) {  // brute force over everything
            spmhd::Vec<Dim> d = ps.pos(a) - ps.pos(b);
            box.minimum_image(d);
            sum += ps.m[b] * spmhd::kernel::w<spmhd::kernel::CubicSpline, Dim>(d.norm(), ps.h[a]);
            dsum += ps.m[b] * spmhd::kernel::dw_dh<spmhd::kernel::CubicSpline, Dim>(d.norm(), ps.h[a]);
            neighbours += b != a && d.norm() < spmhd::kernel::CubicSpline::support * ps.h[a];
        }
        worst_sum = std::max(worst_sum, std::abs(sum - ps.rho[a]) / ps.rho[a]);
        worst_h = std::max(worst_h, std::abs(ps.h[a] - hfact * std::pow(ps.m[a] / ps.rho[a], 1.0 / Dim)) / ps.h[a]);
        const double omega = 1.0 + ps.h[a] / (Dim * ps.rho[a]) * dsum;  // Price 2012, eq. 29
        worst_omega = std::max(worst_omega, std::abs(omega - ps.omega[a]));
    }
    // relative tolerance 1e-4 on h gives ~ d * 1e-4 on rho
    CHECK(worst_sum < 3.0 * Dim * 1e-4);
    CHECK(worst_h < 1e-12);
    CHECK(worst_omega < 1e-3);
    CHECK(sys.density_stats().max_iterations <= 10);
    // the neighbour count of the stats: the gather list's length at the converged h, with a list recorded (the
    // system's pass) and without one (a direct call, from these converged h)
    CHECK(sys.density_stats().neighbour_sum == neighbours);
    auto copy = ps;
    spmhd::neighbours::Tree<Dim> tree;
    tree.build(box, copy.x);
    const auto direct = spmhd::hydro::compute_density<spmhd::kernel::CubicSpline>(
        box, copy, tree, hfact, sys.physics().h_tolerance, sys.physics().max_h_iterations);
    CHECK(direct.neighbour_sum == neighbours);
}

TEST_CASE("at a 1000:1 density contrast h and rho solve the summation, also where groups beside the dense region "
          "collect their members' candidates one by one", "[density]") {
    // a sparse 12^3 lattice with a cube of side 0.1 holding a 12^3 lattice (1000 times denser) at its centre: a
    // sparse group's candidate region (1.1 R h_max = 0.22 around it) takes in the whole cube
    Gas<3> phys{};
    spmhd::ParticleData<3, 3> ps;
    const int nb = 12;
    const double m = 1.0 / (nb * nb * nb), rho_b = 1.0;
    const std::array<spmhd::index_t, 3> n{nb, nb, nb};
    spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Zero(), n, spmhd::Vec<3>::Constant(1.0 / nb), m, rho_b, 1.0, phys.hfact);
    spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Constant(0.45), n, spmhd::Vec<3>::Constant(0.1 / nb), m,
                              1000 * rho_b, 1.0, phys.hfact);
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    spmhd::System<Gas<3>> sys(phys, box, std::move(ps));
    const auto& p = sys.particles();
    CHECK(sys.density_stats().split_groups > 0);
    double worst_sum = 0, worst_h = 0, rho_min = 1e30, rho_max = 0;
    for (spmhd::index_t a = 0; a < p.size(); ++a) {
        double sum = 0;
        for (spmhd::index_t b = 0; b < p.size(); ++b) {  // brute force over everything
            spmhd::Vec<3> d = p.pos(a) - p.pos(b);
            box.minimum_image(d);
            sum += p.m[b] * spmhd::kernel::w<spmhd::kernel::CubicSpline, 3>(d.norm(), p.h[a]);
        }
        worst_sum = std::max(worst_sum, std::abs(sum - p.rho[a]) / p.rho[a]);
        worst_h = std::max(worst_h, std::abs(p.h[a] - phys.hfact * std::cbrt(p.m[a] / p.rho[a])) / p.h[a]);
        rho_min = std::min(rho_min, p.rho[a]);
        rho_max = std::max(rho_max, p.rho[a]);
    }
    CHECK(worst_sum < 9e-4);
    CHECK(worst_h < 1e-12);
    CHECK(rho_max / rho_min > 500);  // the contrast is resolved
}

TEST_CASE("an h iteration that cannot converge names the particle", "[density][errors]") {
    Gas<2> phys;
    phys.max_h_iterations = 1;
    auto make = [&] {
        return spmhd::test::periodic_lattice(phys, 16, 0.4, still<2>, [](const auto&) { return 1.0; });
    };
    CHECK_THROWS_AS(make(), spmhd::InputError);  // at set-up: the initial state cannot be evolved (bad input)
    CHECK_THROWS_WITH(make(), Catch::Contains("smoothing length of particle") && Catch::Contains("did not converge") &&
                                  Catch::Contains("candidate neighbours") && Catch::Contains("last h values"));
}

TEST_CASE("bad particle data is refused with the particle and value named", "[errors]") {
    using Phys = Gas<1>;
    auto base = [] {
        spmhd::ParticleData<1> ps;
        spmhd::setup::add_lattice(ps, spmhd::Vec<1>::Zero(), std::array<spmhd::index_t, 1>{32}, spmhd::Vec<1>::Constant(1.0 / 32),
                                  1.0 / 32, 1.0, 1.0, 1.2);
        return ps;
    };
    const auto box = spmhd::Box<1>::fully_periodic(spmhd::Vec<1>::Zero(), spmhd::Vec<1>::Ones());
    auto expect = [&](auto&& mutate, const char* text) {
        auto ps = base();
        mutate(ps);
        CHECK_THROWS_WITH(spmhd::System<Phys>(Phys{}, box, ps), Catch::Contains("particle 5") && Catch::Contains(text));
    };
    expect([](auto& ps) { ps.m[5] = -1; }, "mass m = -1");
    expect([](auto& ps) { ps.m[5] = 0; }, "mass m = 0");
    expect([](auto& ps) { ps.h[5] = 0; }, "smoothing length h = 0");
    expect([](auto& ps) { ps.u[5] = -0.5; }, "internal energy u = -0.5");
    expect([](auto& ps) { ps.x(5, 0) = std::nan(""); }, "non-finite position");
    expect([](auto& ps) { ps.v(5, 0) = INFINITY; }, "non-finite velocity");

    Phys bad;
    bad.courant = 1.0;
    CHECK_THROWS_WITH(spmhd::System<Phys>(bad, box, base()), Catch::Contains("courant"));
    Phys bad_gamma;
    bad_gamma.eos.gamma = 0.9;
    CHECK_THROWS_WITH(spmhd::System<Phys>(bad_gamma, box, base()), Catch::Contains("gamma"));
    Phys bad_hfact;
    bad_hfact.hfact = 5;
    CHECK_THROWS_WITH(spmhd::System<Phys>(bad_hfact, box, base()), Catch::Contains("hfact"));
}

TEST_CASE("particles outside a periodic box are wrapped and counted", "[errors]") {
    spmhd::ParticleData<1> ps;
    spmhd::setup::add_lattice(ps, spmhd::Vec<1>::Zero(), std::array<spmhd::index_t, 1>{32}, spmhd::Vec<1>::Constant(1.0 / 32),
                              1.0 / 32, 1.0, 1.0, 1.2);
    ps.x(3, 0) += 1.0;
    ps.x(7, 0) -= 2.0;
    const auto box = spmhd::Box<1>::fully_periodic(spmhd::Vec<1>::Zero(), spmhd::Vec<1>::Ones());
    spmhd::System<Gas<1>> sys(Gas<1>{}, box, ps);
    CHECK(sys.wrapped_at_setup() == 2);
    CHECK(sys.particles().x(3, 0) == Approx(3.5 / 32));
    CHECK(sys.particles().x(7, 0) == Approx(7.5 / 32));
}

TEST_CASE("a query takes no minimum image where it cannot reach the periodic boundary, with the same candidates "
          "and separations as with it",
          "[density][periodic]") {
    // A periodic box of unequal sides, points filling it (some on its lower faces), and queries (a box widened by a
    // radius) from deep inside to across the boundary: in each the distance tests with the narrowed image
    // directions (images_reached) must keep the same points, with bitwise the same separations, as with every
    // periodic direction imaged.
    using spmhd::Vec;
    spmhd::Box<3> box = spmhd::Box<3>::fully_periodic(Vec<3>(0.0, -0.5, 2.0), Vec<3>(1.3, 0.7, 3.0));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::size_t n = 3000;
    std::array<std::vector<double>, 3> x;
    std::vector<std::int64_t> index(n);
    for (std::size_t k = 0; k < 3; ++k) x[k].resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        index[j] = static_cast<std::int64_t>(j);
        for (int k = 0; k < 3; ++k)
            x[static_cast<std::size_t>(k)][j] = j % 50 == 0 ? box.lo[k] : box.lo[k] + unit(rng) * box.length(k);
    }
    const std::array<const double*, 3> xs{x[0].data(), x[1].data(), x[2].data()};
    const std::array<const double*, 1> in{x[0].data()};  // (a column carried along)
    auto run = [&](bool to_box, const Vec<3>& lo, const Vec<3>& hi, double radius, const std::array<bool, 3>& image) {
        double L[3], half_L[3];
        box.image_periods(L, half_L, image);
        const std::array<double, 3> Ls{L[0], L[1], L[2]}, half_Ls{half_L[0], half_L[1], half_L[2]};
        const std::array<double, 3> centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
        const std::array<double, 3> half{0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2])};
        std::vector<std::int64_t> kept(n + spmhd::simd::compress_slack);
        std::vector<double> r2(n + spmhd::simd::compress_slack), carried(n + spmhd::simd::compress_slack);
        std::array<std::vector<double>, 3> d;
        for (auto& c : d) c.resize(n + spmhd::simd::compress_slack);
        const std::size_t count =
            to_box ? spmhd::simd::compress_within_box<3>(xs, centre, half, Ls, half_Ls, radius * radius, index.data(), in,
                                                        n, kept.data(), std::array<double*, 1>{carried.data()})
                   : spmhd::simd::compress_within<3>(xs, centre, Ls, half_Ls, radius * radius, index.data(), in, n,
                                                    kept.data(), r2.data(), {d[0].data(), d[1].data(), d[2].data()},
                                                    std::array<double*, 1>{carried.data()});
        kept.resize(count);
        std::vector<double> values;  // the separations and r^2 as kept (to a point), or the carried column
        for (std::size_t j = 0; j < count; ++j) {
            values.push_back(carried[j]);
            if (!to_box) values.insert(values.end(), {r2[j], d[0][j], d[1][j], d[2][j]});
        }
        return std::pair{kept, values};
    };
    int narrowed = 0, kept_some = 0;
    for (int q = 0; q < 400; ++q) {
        const bool to_box = q % 2 == 0;
        Vec<3> lo, hi;
        for (int k = 0; k < 3; ++k) {
            const double a = box.lo[k] + unit(rng) * box.length(k), w = to_box ? 0.1 * unit(rng) * box.length(k) : 0.0;
            lo[k] = a;
            hi[k] = std::min(a + w, box.hi[k]);
        }
        const double radius = 0.3 * unit(rng);  // below half the smallest side less the widest query box
        const std::array<bool, 3> all{true, true, true};
        const std::array<bool, 3> image = spmhd::hydro::detail::images_reached(box, lo, hi, radius, all);
        narrowed += !image[0] || !image[1] || !image[2];
        const auto full = run(to_box, lo, hi, radius, all), narrow = run(to_box, lo, hi, radius, image);
        kept_some += !full.first.empty();
        REQUIRE(narrow.first == full.first);
        REQUIRE(narrow.second == full.second);  // bitwise
    }
    CHECK(narrowed > 100);   // the narrowing did act
    CHECK(narrowed < 400);   // and queries across the boundary kept their images
    CHECK(kept_some > 300);
}

TEST_CASE("equal masses take a path that copies no mass column, with the same bits as the general one",
          "[density]") {
    // A jittered 3D lattice in a shear flow, every mass equal (the fast path), against the same particles with one
    // mass changed in its last bits (the general path for all).  Every particle out of that one's reach sums the same
    // masses over the same candidates, so its h, rho, Omega, velocity gradient and gather list must agree bit for bit.
    using Phys = spmhd::Hydro<3, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;
    auto sys = spmhd::test::periodic_lattice(
        Phys{}, 12, 0.3, [](const spmhd::Vec<3>& x) { return spmhd::Vec<3>(std::sin(6.28 * x[1]), 0.3 * x[0], 0.0); },
        [](const auto&) { return 1.0; });
    const auto& box = sys.box();
    const auto& phys = sys.physics();
    auto equal = sys.particles();
    auto unequal = equal;
    const spmhd::index_t changed = 100;
    unequal.m[changed] *= 1.0 + 0x1p-40;
    REQUIRE(unequal.m[changed] != equal.m[changed]);
    auto solve = [&](spmhd::ParticleData<3, 3>& ps) {
        spmhd::neighbours::Tree<3> tree;
        tree.build(box, ps.x);
        spmhd::neighbours::CsrList gather;
        spmhd::hydro::compute_density<spmhd::kernel::CubicSpline>(box, ps, tree, phys.hfact, phys.h_tolerance,
                                                                   phys.max_h_iterations, false, &gather);
        return gather;
    };
    const auto list_equal = solve(equal), list_unequal = solve(unequal);
    const double R = spmhd::kernel::CubicSpline::support;
    int compared = 0, mismatched = 0, near_changed_differ = 0;
    for (spmhd::index_t a = 0; a < equal.size(); ++a) {
        spmhd::Vec<3> d = equal.pos(a) - equal.pos(changed);
        box.minimum_image(d);
        const bool same = equal.h[a] == unequal.h[a] && equal.rho[a] == unequal.rho[a] &&
                          equal.omega[a] == unequal.omega[a] && equal.divv[a] == unequal.divv[a] &&
                          equal.shear2[a] == unequal.shear2[a] &&
                          std::equal(list_equal.begin(a), list_equal.end(a), list_unequal.begin(a),
                                     list_unequal.end(a));
        if (d.norm() > 1.1 * R * std::max(equal.h[a], unequal.h[a])) {
            ++compared;
            mismatched += same ? 0 : 1;
        } else {
            near_changed_differ += same ? 0 : 1;
        }
    }
    CHECK(compared > 1600);
    CHECK(mismatched == 0);
    CHECK(near_changed_differ > 0);  // the changed mass was seen where it is in reach
}

TEST_CASE("the density pass's candidate buffers keep room for what a pass needs, not for the most ever held",
          "[density][memory]") {
    using Candidates = spmhd::hydro::detail::Candidates<3, double>;
    constexpr std::size_t slack = spmhd::simd::compress_slack;
    Candidates near(Candidates::Role::near);
    near.reserve(100000);  // e.g. the set-up's first h iteration from a poor guess
    CHECK(near.index.size() == (100000 + slack) * 5 / 4);  // grown to 1.25 times the need
    CHECK(near.r2.size() == near.index.size());
    CHECK(near.x[0].empty());  // a near list holds separations, not positions
    near.release_excess();  // this pass needed all of it: kept
    CHECK(near.index.size() == (100000 + slack) * 5 / 4);
    near.reserve(3000);  // the steps need far less
    near.release_excess();
    CHECK(near.index.size() == (3000 + slack) * 5 / 4);
    for (std::size_t k = 0; k < 3; ++k) CHECK(near.d[k].size() == near.index.size());
    CHECK(near.mask.size() == spmhd::simd::mask_bytes(near.index.size()));
    near.reserve(3500);  // within the room: nothing reallocated
    near.release_excess();
    CHECK(near.index.size() == (3000 + slack) * 5 / 4);
    near.release_excess();  // a pass that reserved nothing: down to the floor of 1024 entries
    CHECK(near.index.size() == 1024);
    Candidates source;  // a source holds positions, not separations
    source.reserve(10);
    CHECK(source.x[2].size() == source.index.size());
    CHECK(source.r2.empty());
}
