// SPDX-License-Identifier: MIT
// Leapfrog's fused passes (System::kick_drift_predict, System::close_step) against the kick-drift-kick written out
// with the System's separate building blocks (kick, drift, compute_rates, end_step): the same arithmetic in the same
// order, so every field is bitwise the same after several steps, in MHD with cleaning (B/rho and psi evolved) and in
// hydro with boundary particles (held fixed, drifting with their own velocity).
#include <catch2/catch.hpp>

#include "support/same_bits.hpp"

#include <spmhd/spmhd.hpp>

#include <algorithm>

namespace {
using spmhd::test::same_bits;
using K = spmhd::kernel::CubicSpline;
using E = spmhd::eos::IdealGas;
using Mhd = spmhd::MHD<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                       spmhd::dissipation::Conductivity,
                       spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                       spmhd::divb::ConstrainedVariableSpeed>;
using Gas = spmhd::Hydro<1, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                         spmhd::dissipation::Conductivity>;

/// One kick-drift-kick step from the separate building blocks (the sequence Leapfrog ran before its passes were fused).
template <class Sys>
void reference_step(Sys& sys) {
    using P = typename Sys::physics_type;
    const double dt = sys.timestep();
    auto& ps = sys.particles();
    sys.kick(dt / 2);
    const auto v_half = ps.v;
    const auto u_half = ps.u;
    const auto B_half = ps.Bevol;
    const auto psi_half = ps.psi;
    sys.drift(dt);
    sys.kick(dt / 2);
    sys.compute_rates();
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        if (ps.is_fixed(a)) continue;
        ps.v.row(a) = v_half.row(a) + (dt / 2) * ps.a.row(a);
        if constexpr (P::eos_type::evolves_energy) ps.u[a] = u_half[a] + (dt / 2) * ps.du[a];
        if constexpr (P::magnetic) {
            ps.Bevol.row(a) = B_half.row(a) + (dt / 2) * ps.dBevol.row(a);
            ps.psi[a] = psi_half[a] + (dt / 2) * ps.dpsi[a];
        }
    }
    sys.end_step(dt);
}

template <class Sys>
void require_identical(const Sys& s1, const Sys& s2) {
    const auto& p = s1.particles();
    const auto& q = s2.particles();
    CHECK(s1.time() == s2.time());
    CHECK(s1.steps() == s2.steps());
    CHECK(s1.timestep() == s2.timestep());
#define SPMHD_SAME(field) CHECK(same_bits(p.field, q.field))
    SPMHD_SAME(x); SPMHD_SAME(v); SPMHD_SAME(u); SPMHD_SAME(h); SPMHD_SAME(rho); SPMHD_SAME(omega);
    SPMHD_SAME(P); SPMHD_SAME(a); SPMHD_SAME(du); SPMHD_SAME(divv); SPMHD_SAME(ddivv_dt); SPMHD_SAME(alpha);
    SPMHD_SAME(vsig); SPMHD_SAME(B); SPMHD_SAME(Bevol); SPMHD_SAME(dBevol); SPMHD_SAME(alphaB); SPMHD_SAME(psi);
    SPMHD_SAME(dpsi); SPMHD_SAME(ch);
#undef SPMHD_SAME
}

/// `make()` twice (the set-up is deterministic): one copy stepped by Leapfrog, one by reference_step.
template <class Make>
void compare(Make make, int steps) {
    auto fused = make();
    auto reference = make();
    spmhd::Leapfrog stepper;
    const auto x0 = fused.particles().x;
    for (int i = 0; i < steps; ++i) {
        stepper.step(fused);
        reference_step(reference);
    }
    require_identical(fused, reference);
    CHECK(stepper.force_evaluations() == steps);
    CHECK((fused.particles().x - x0).abs().maxCoeff() > 0);  // the particles moved
}
}  // namespace

TEST_CASE("Leapfrog's fused passes give the bits of kick, drift, kick, rates and the closing kick in turn",
          "[time][leapfrog]") {
    SECTION("MHD, Orszag-Tang vortex: B/rho and psi evolved") {
        compare([] {
            Mhd phys;
            phys.eos.gamma = 5.0 / 3.0;
            return spmhd::setup::orszag_tang(phys, 16);
        }, 6);
    }
    SECTION("hydro, Sod shock tube with boundary particles") {
        auto make = [] {
            Gas phys;
            phys.eos.gamma = 1.4;
            return spmhd::setup::shock_tube(phys, spmhd::setup::sod(64));
        };
        const auto sys = make();
        const auto& fixed = sys.particles().fixed;
        REQUIRE(std::any_of(fixed.begin(), fixed.end(), [](std::uint8_t f) { return f != 0; }));
        compare(make, 10);
    }
}
