// SPDX-License-Identifier: MIT
// A System is a value: a copy (constructed or assigned) owns its particles, neighbour lists and scratch, so that the
// original and the copy, stepped in turn, evolve exactly as either would alone (e.g. a copy kept to retry a step).
#include <catch2/catch.hpp>

#include "support/same_bits.hpp"

#include <spmhd/spmhd.hpp>

namespace {
using spmhd::test::same_bits;
using Mhd = spmhd::MHD<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                       spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity,
                       spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                       spmhd::divb::ConstrainedVariableSpeed>;

spmhd::System<Mhd> vortex() {
    Mhd phys;
    phys.eos.gamma = 5.0 / 3.0;
    return spmhd::setup::orszag_tang(phys, 16);
}

template <class Sys>
bool identical(const Sys& s1, const Sys& s2) {
    const auto& p = s1.particles();
    const auto& q = s2.particles();
    return s1.time() == s2.time() && s1.timestep() == s2.timestep() && same_bits(p.x, q.x) && same_bits(p.v, q.v) &&
           same_bits(p.u, q.u) && same_bits(p.h, q.h) && same_bits(p.rho, q.rho) && same_bits(p.a, q.a) &&
           same_bits(p.Bevol, q.Bevol) && same_bits(p.psi, q.psi) && same_bits(p.alpha, q.alpha) &&
           same_bits(p.alphaB, q.alphaB) && s1.neighbour_list().pairs() == s2.neighbour_list().pairs();
}
}  // namespace

TEST_CASE("a copied System evolves as the original, stepped in turn with it", "[physics][system]") {
    spmhd::Leapfrog step_original, step_copy, step_alone;
    auto original = vortex();
    auto alone = vortex();  // the yardstick: stepped on its own
    for (int i = 0; i < 3; ++i) step_original.step(original), step_alone.step(alone);
    auto copy = original;
    auto assigned = vortex();
    assigned = original;
    spmhd::Leapfrog step_assigned;
    for (int i = 0; i < 4; ++i) {
        step_original.step(original);
        step_copy.step(copy);
        step_assigned.step(assigned);
        step_alone.step(alone);
    }
    CHECK(identical(original, alone));
    CHECK(identical(copy, alone));
    CHECK(identical(assigned, alone));
    CHECK(original.steps() == 7);
    CHECK(copy.steps() == 7);
}
