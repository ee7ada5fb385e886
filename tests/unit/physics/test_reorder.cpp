// SPDX-License-Identifier: MIT
// System::reorder_particles and set_reorder_interval: the particles permuted into the tree's Morton order between
// steps, with the tree and the neighbour list renamed to match, so that a reordered run is the same run particle for
// particle (original_index) up to the order in which the few extra pairs are summed (round-off).
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace {
using K = spmhd::kernel::CubicSpline;
using E = spmhd::eos::IdealGas;
using Mhd = spmhd::MHD<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                       spmhd::dissipation::Conductivity,
                       spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                       spmhd::divb::ConstrainedVariableSpeed>;
using Gas = spmhd::Hydro<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                         spmhd::dissipation::Conductivity>;

spmhd::System<Mhd> vortex() {
    Mhd phys;
    phys.eos.gamma = 5.0 / 3.0;
    return spmhd::setup::orszag_tang(phys, 24);
}
spmhd::System<Gas> sod() {
    Gas phys;
    phys.eos.gamma = 1.4;
    auto params = spmhd::setup::sod(32);
    params.n_transverse = 16;
    return spmhd::setup::shock_tube(phys, params);
}

/// The largest difference of a field between particle a of `r` and particle original_index(a) of `s` (never
/// reordered), relative to the field's largest magnitude.
template <class Field>
double mismatch(const Field& fr, const Field& fs, const std::vector<spmhd::index_t>& original) {
    double worst = 0;
    const double scale = std::max(1e-300, double(fs.abs().maxCoeff()));
    for (spmhd::index_t a = 0; a < fr.rows(); ++a)
        for (int k = 0; k < fr.cols(); ++k)
            worst = std::max(worst, std::abs(double(fr(a, k) - fs(original[std::size_t(a)], k))) / scale);
    return worst;
}

/// Steps `reordered` (every `interval` steps) and `plain` (never) side by side and compares them particle for particle.
template <class Sys>
void compare(Sys reordered, Sys plain, int interval, int steps) {
    reordered.set_reorder_interval(interval);
    REQUIRE(reordered.reorder_interval() == interval);
    spmhd::Leapfrog s1, s2;
    for (int i = 0; i < steps; ++i) s1.step(reordered), s2.step(plain);
    const auto n = reordered.particles().size();
    std::vector<spmhd::index_t> original(static_cast<std::size_t>(n));
    for (spmhd::index_t a = 0; a < n; ++a) original[std::size_t(a)] = reordered.original_index(a);
    std::vector<spmhd::index_t> sorted = original;
    std::sort(sorted.begin(), sorted.end());
    bool permutation = true, moved = false;
    for (spmhd::index_t a = 0; a < n; ++a) {
        permutation = permutation && sorted[std::size_t(a)] == a;
        moved = moved || original[std::size_t(a)] != a;
    }
    REQUIRE(permutation);
    CHECK(moved);  // the particles were reordered
    const auto& p = reordered.particles();
    const auto& q = plain.particles();
    CHECK(reordered.time() == plain.time());
    CHECK(std::abs(reordered.timestep() - plain.timestep()) <= 1e-12 * plain.timestep());
    const double tol = 1e-11;
    CHECK(mismatch(p.x, q.x, original) < tol);
    CHECK(mismatch(p.v, q.v, original) < tol);
    CHECK(mismatch(p.u, q.u, original) < tol);
    CHECK(mismatch(p.h, q.h, original) < tol);
    CHECK(mismatch(p.rho, q.rho, original) < tol);
    CHECK(mismatch(p.a, q.a, original) < tol);
    CHECK(mismatch(p.alpha, q.alpha, original) < tol);
    CHECK(mismatch(p.Bevol, q.Bevol, original) < tol);
    CHECK(mismatch(p.psi, q.psi, original) < tol);
    bool fixed_moved_along = true;
    for (spmhd::index_t a = 0; a < n; ++a)
        fixed_moved_along = fixed_moved_along && p.fixed[std::size_t(a)] == q.fixed[std::size_t(original[std::size_t(a)])];
    CHECK(fixed_moved_along);
    // the neighbour list (reordered at the last step's end) holds the same neighbours, renamed
    bool same_neighbours = reordered.neighbour_list().pairs() == plain.neighbour_list().pairs();
    for (spmhd::index_t a = 0; same_neighbours && a < n; ++a) {
        std::multiset<spmhd::index_t> mine, theirs;
        reordered.neighbour_list().for_each(a, [&](spmhd::index_t b) { mine.insert(original[std::size_t(b)]); });
        plain.neighbour_list().for_each(original[std::size_t(a)], [&](spmhd::index_t b) { theirs.insert(b); });
        same_neighbours = mine == theirs;
    }
    CHECK(same_neighbours);
    // the extra pairs were renamed, not searched for again: the same as a search on the renamed gather list
    const auto list = reordered.neighbour_list();
    spmhd::neighbours::CsrList found;
    spmhd::neighbours::ListWorkspace ws;
    spmhd::neighbours::extra_pairs(*list.gather, reordered.box(), p.x, p.h,
                                   double(Sys::physics_type::kernel_type::support), found, ws);
    CHECK(found.offset == list.extra->offset);
    CHECK(found.index == list.extra->index);
}
}  // namespace

TEST_CASE("a System reordered along the Morton curve between steps evolves as one that is not",
          "[physics][reorder]") {
    SECTION("MHD, Orszag-Tang vortex, reordered every 2 steps") { compare(vortex(), vortex(), 2, 8); }
    SECTION("MHD, reordered every step") { compare(vortex(), vortex(), 1, 5); }
    SECTION("hydro, 2D Sod shock tube with boundary particles, every 3 steps") { compare(sod(), sod(), 3, 12); }
}

TEST_CASE("a negative reorder interval is refused, naming it", "[physics][reorder]") {
    auto sys = vortex();
    CHECK_THROWS_WITH(sys.set_reorder_interval(-3), Catch::Contains("-3") && Catch::Contains("negative"));
    CHECK(sys.reorder_interval() == 0);
    CHECK(sys.original_index(7) == 7);  // not reordered
}

TEST_CASE("original indices restored into a System: a permutation, else refused by name", "[physics][reorder]") {
    auto sys = vortex();
    const auto n = sys.particles().size();
    std::vector<spmhd::index_t> reversed(static_cast<std::size_t>(n));
    for (spmhd::index_t a = 0; a < n; ++a) reversed[std::size_t(a)] = n - 1 - a;
    sys.restore_original_indices(reversed);
    CHECK(sys.original_index(0) == n - 1);
    CHECK(sys.original_index(n - 1) == 0);

    auto bad = reversed;
    bad[5] = bad[9];
    CHECK_THROWS_WITH(sys.restore_original_indices(bad), Catch::Contains("particle 9") && Catch::Contains("twice"));
    bad = reversed;
    bad[3] = n;
    CHECK_THROWS_WITH(sys.restore_original_indices(bad), Catch::Contains("particle 3") && Catch::Contains("outside"));
    bad.pop_back();
    CHECK_THROWS_WITH(sys.restore_original_indices(bad), Catch::Contains("for " + std::to_string(n) + " particles"));
    CHECK(sys.original_index(0) == n - 1);  // unchanged by the refusals

    std::vector<spmhd::index_t> identity(static_cast<std::size_t>(n));
    for (spmhd::index_t a = 0; a < n; ++a) identity[std::size_t(a)] = a;
    sys.restore_original_indices(identity);
    CHECK(sys.original_index(7) == 7);
}
