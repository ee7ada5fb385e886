// SPDX-License-Identifier: MIT
// setup::sort_along_morton_curve: the particles are only reordered.  Every field moves with its particle, the tree
// of the sorted set is the identity order, and a System built from the sorted set gives each particle the same
// density, h and Omega (bitwise: the density sums run in the same slot order) and the same rates and trajectory up
// to round-off (the extra pairs of the symmetric list are visited in index order, which the sort changes).
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace {
using Phys = spmhd::MHD<3, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                        spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity,
                        spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                        spmhd::divb::ConstrainedVariableSpeed>;
using Particles = spmhd::ParticleData<3>;

/// 8^3 jittered lattice in the periodic unit box with a sheared, magnetised flow.
Particles jittered_lattice(const spmhd::Box<3>& box, double hfact) {
    Particles ps;
    const int nx = 8;
    spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Zero(), {nx, nx, nx}, spmhd::Vec<3>::Constant(1.0 / nx),
                              1.0 / (nx * nx * nx), 1.0, 1.0, hfact);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> uni(-1, 1);
    const double two_pi = 2 * std::numbers::pi;
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        for (int k = 0; k < 3; ++k) ps.x(a, k) = box.wrap(k, ps.x(a, k) + 0.02 * uni(rng));
        ps.v(a, 0) = 0.1 * std::sin(two_pi * ps.x(a, 1));
        ps.v(a, 1) = 0.1 * std::sin(two_pi * ps.x(a, 2));
        ps.B(a, 0) = 0.3;
        ps.B(a, 1) = 0.1 * std::cos(two_pi * ps.x(a, 0));
        ps.Bevol.row(a) = ps.B.row(a);  // rho = 1
        ps.u[a] = 1 + 0.1 * uni(rng);
    }
    return ps;
}
}  // namespace

TEST_CASE("sort_along_morton_curve reorders the particles and changes no result beyond round-off", "[setup][tree]") {
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    Phys phys;
    const Particles original = jittered_lattice(box, phys.hfact);
    Particles sorted = original;
    spmhd::setup::sort_along_morton_curve(sorted, box);

    spmhd::neighbours::Tree<3> tree;
    tree.build(box, original.x);
    const spmhd::index_t n = original.size();
    bool moved = false;
    for (spmhd::index_t j = 0; j < n; ++j) {  // sorted j is original order[j], every field with it
        const spmhd::index_t a = tree.index_of(static_cast<std::size_t>(j));
        moved = moved || a != j;
        REQUIRE((sorted.x.row(j) == original.x.row(a)).all());
        REQUIRE((sorted.v.row(j) == original.v.row(a)).all());
        REQUIRE((sorted.B.row(j) == original.B.row(a)).all());
        REQUIRE(sorted.u[j] == original.u[a]);
        REQUIRE(sorted.h[j] == original.h[a]);
        REQUIRE(sorted.m[j] == original.m[a]);
    }
    CHECK(moved);  // the lattice order is not the Morton order
    spmhd::neighbours::Tree<3> again;
    again.build(box, sorted.x);
    for (spmhd::index_t j = 0; j < n; ++j) REQUIRE(again.index_of(static_cast<std::size_t>(j)) == j);

    spmhd::System<Phys> s1(phys, box, original), s2(phys, box, sorted);
    spmhd::Leapfrog l1, l2;
    for (int step = 0; step < 3; ++step) {
        l1.step(s1);
        l2.step(s2);
    }
    const auto& p = s1.particles();
    const auto& q = s2.particles();
    double amax = 0, dx = 0, da = 0;
    for (spmhd::index_t j = 0; j < n; ++j) amax = std::max(amax, p.a.row(j).matrix().norm());
    bool same_density_first = true;
    spmhd::System<Phys> f1(phys, box, original), f2(phys, box, sorted);  // first density pass: bitwise
    for (spmhd::index_t j = 0; j < n; ++j) {
        const spmhd::index_t a = tree.index_of(static_cast<std::size_t>(j));
        same_density_first = same_density_first && f2.particles().rho[j] == f1.particles().rho[a] &&
                             f2.particles().h[j] == f1.particles().h[a] && f2.particles().omega[j] == f1.particles().omega[a];
        dx = std::max(dx, (q.x.row(j) - p.x.row(a)).matrix().norm());
        da = std::max(da, (q.a.row(j) - p.a.row(a)).matrix().norm());
    }
    CHECK(same_density_first);
    CHECK(dx < 1e-13);
    CHECK(da < 1e-11 * amax);
    CHECK(s1.timestep() == Approx(s2.timestep()).epsilon(1e-12));
}
