// SPDX-License-Identifier: MIT
// System::set_tree_rebuild_interval: between builds the density pass's tree is refreshed (neighbours::Tree::refresh)
// and its clusters' walks kept (hydro::KeptClusterRuns).  A run so made finds the same neighbours at every pass as a
// run that builds the tree at every pass, and differs from it by round-off only (its sums run in the order of the
// tree's slots, which a build changes a little).
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {
using Mhd = spmhd::MHD<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                       spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                       spmhd::dissipation::Conductivity,
                       spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                       spmhd::divb::ConstrainedVariableSpeed>;

spmhd::System<Mhd> vortex() {
    Mhd phys;
    phys.eos.gamma = 5.0 / 3.0;
    return spmhd::setup::orszag_tang(phys, 24);
}

/// The largest difference of a field between the two runs, relative to its largest magnitude.
template <class Field>
double mismatch(const Field& a, const Field& b) {
    const double scale = std::max(1e-300, double(b.abs().maxCoeff()));
    return double((a - b).abs().maxCoeff()) / scale;
}
}  // namespace

TEST_CASE("System: a tree refreshed between builds finds the same neighbours as one built at every pass",
          "[physics][system][tree]") {
    auto built = vortex(), refreshed = vortex();
    built.set_tree_rebuild_interval(1);
    REQUIRE(built.tree_rebuild_interval() == 1);
    REQUIRE(refreshed.tree_rebuild_interval() == 4);  // the default
    spmhd::Leapfrog s1, s2;
    for (int step = 0; step < 24; ++step) {  // (the Orszag-Tang flow carries particles across the periodic edges)
        s1.step(built), s2.step(refreshed);
        REQUIRE(refreshed.density_stats().neighbour_sum == built.density_stats().neighbour_sum);
    }
    const auto& a = refreshed.particles();
    const auto& b = built.particles();
    CHECK(mismatch(a.rho, b.rho) < 1e-11);
    CHECK(mismatch(a.x, b.x) < 1e-11);
    CHECK(mismatch(a.v, b.v) < 1e-9);
    CHECK(mismatch(a.B, b.B) < 1e-9);
    // the time steps come from the same fields to round-off: equal to round-off, not bit for bit (with -O2
    // -march=native the two times differed in the last bits, as the sums' order allows)
    CHECK(std::abs(refreshed.time() - built.time()) <= 1e-12 * built.time());
    CHECK(built.time() > 0);
}

TEST_CASE("System: the tree's rebuild interval and skin are checked", "[physics][system][tree]") {
    auto sys = vortex();
    CHECK_THROWS_AS(sys.set_tree_rebuild_interval(0), std::invalid_argument);
    CHECK_THROWS_AS(sys.set_tree_skin(-0.1), std::invalid_argument);
    CHECK_THROWS_AS(sys.set_tree_skin(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    CHECK_NOTHROW(sys.set_tree_skin(0.0));
}
