// SPDX-License-Identifier: MIT
// Guards during a run, each provoked: RunGuard (diagnostics/guards.hpp: time step floor and collapse, div B warn
// and stop, energy drift warning) and the System's own stops (negative internal energy, h iteration).
#include <catch2/catch.hpp>

#include "support/fpe.hpp"

#include <spmhd/diagnostics/guards.hpp>
#include <spmhd/spmhd.hpp>

#include <cmath>
#include <numbers>
#include <string>

namespace {
using Catch::Contains;
using spmhd::diagnostics::GuardLevel;
using spmhd::diagnostics::GuardLimits;
using spmhd::diagnostics::RunGuard;
using Gas1 = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;
using Sod = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                         spmhd::dissipation::Viscosity<spmhd::switches::Constant>, spmhd::dissipation::Conductivity>;
using Mhd2 = spmhd::MHD<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas, spmhd::divb::None>;
constexpr double two_pi = 2 * std::numbers::pi;

auto sod_tube() {
    Sod phys;
    phys.eos.gamma = 1.4;
    return spmhd::setup::shock_tube(phys, spmhd::setup::sod(100));
}

/// 1D periodic lattice of 64 particles, rho = 1, with velocity v(x) and internal energy u0.
template <class Phys, class V>
spmhd::System<Phys> line(Phys phys, V&& v, double u0) {
    spmhd::ParticleData<1, Phys::vdim> ps;
    spmhd::setup::add_lattice(ps, spmhd::Vec<1>::Zero(), std::array<spmhd::index_t, 1>{64}, spmhd::Vec<1>::Constant(1.0 / 64),
                              1.0 / 64, 1.0, u0, 1.2);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) ps.v(a, 0) = v(ps.x(a, 0));
    return spmhd::System<Phys>(phys, spmhd::Box<1>::fully_periodic(spmhd::Vec<1>::Zero(), spmhd::Vec<1>::Ones()), ps);
}

/// 2D periodic MHD lattice (32^2) with B = (1 + b sin 2 pi x, 0.5, 0): div B = 2 pi b cos 2 pi x != 0 and no
/// cleaning, so the div B measure is ~ h 2 pi b <|cos|>/|B| and stays there.
spmhd::System<Mhd2> divergent_field(double b) {
    spmhd::ParticleData<2, 3> ps;
    const int nx = 32;
    spmhd::setup::add_lattice(ps, spmhd::Vec<2>::Zero(), std::array<spmhd::index_t, 2>{nx, nx},
                              spmhd::Vec<2>::Constant(1.0 / nx), 1.0 / (nx * nx), 1.0, 1.0, 1.2);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        ps.B(a, 0) = 1 + b * std::sin(two_pi * ps.x(a, 0));
        ps.B(a, 1) = 0.5;
    }
    Mhd2 phys;
    phys.eos.gamma = 5.0 / 3.0;
    return spmhd::System<Mhd2>(phys, spmhd::Box<2>::fully_periodic(spmhd::Vec<2>::Zero(), spmhd::Vec<2>::Ones()), ps);
}
}  // namespace

TEST_CASE("RunGuard: a clean Sod run raises nothing", "[guards]") {
    auto sys = sod_tube();
    RunGuard guard;  // the default limits
    guard.start(sys);
    spmhd::Leapfrog stepper;
    GuardLevel worst = GuardLevel::ok;
    spmhd::time::integrate_until(stepper, sys, 0.1, [&](const auto& s) { worst = std::max(worst, guard.check(s).level); });
    INFO("energy drift " << std::abs(RunGuard::energy(sys) / RunGuard::energy(sod_tube()) - 1));
    CHECK(worst == GuardLevel::ok);
    CHECK(guard.history().empty());
}

TEST_CASE("RunGuard: a time step below dt_min or collapsing stops the run", "[guards][timestep]") {
    auto sys = sod_tube();
    const double dt0 = sys.timestep();
    SECTION("below the floor") {
        GuardLimits lim;
        lim.dt_min = 2 * dt0;
        RunGuard guard(lim);
        const auto r = guard.check(sys);
        REQUIRE(r.stop());
        REQUIRE(r.events.size() == 1);
        CHECK(r.events[0].guard == "dt_min");
        CHECK(r.events[0].value == dt0);
        CHECK_THAT(r.events[0].message, Contains("below the minimum dt_min"));
        CHECK_THROWS_AS(RunGuard::raise(r), spmhd::PhysicsError);
        CHECK_THROWS_WITH(RunGuard::raise(r), Contains("spmhd::RunGuard: stop: the time step"));
    }
    SECTION("collapsing: one particle kicked to 1000 times the sound speed") {
        GuardLimits lim;
        lim.dt_collapse = 1e-2;
        RunGuard guard(lim);
        guard.start(sys);
        spmhd::Leapfrog stepper;
        stepper.step(sys);
        CHECK(guard.check(sys).level == GuardLevel::ok);
        spmhd::index_t a = sys.particles().size() / 2;
        while (sys.particles().is_fixed(a)) ++a;
        sys.particles().v(a, 0) = 1e3;  // v_sig ~ 1e3 c_s: the next Courant step is ~1e-3 of the last
        sys.compute_rates();            // the rates (and dt) a stepper would see next
        const auto r = guard.check(sys);
        INFO("dt before " << dt0 << ", after " << sys.timestep());
        REQUIRE(r.stop());
        CHECK(r.events[0].guard == "dt_collapse");
        CHECK_THAT(r.events[0].message, Contains("collapsed"));
    }
}

TEST_CASE("RunGuard: the div B measure warns once, then stops", "[guards][divb]") {
    auto sys = divergent_field(0.3);
    const double d = spmhd::diagnostics::divb_error(sys.particles()).mean;
    INFO("div B measure " << d);
    REQUIRE(d > 0.02);
    GuardLimits lim;
    lim.divb_warn = 0.5 * d;
    lim.divb_stop = 4 * d;
    RunGuard guard(lim);
    auto r = guard.check(sys);
    REQUIRE(r.level == GuardLevel::warning);
    REQUIRE(r.events.size() == 1);
    CHECK(r.events[0].guard == "divb");
    CHECK(r.events[0].value == d);
    CHECK_THAT(r.events[0].message, Contains("warning: the div B measure"));
    CHECK(guard.check(sys).events.empty());  // warned once
    // a field twice as divergent crosses the stop threshold
    auto worse = divergent_field(2.5);
    r = guard.check(worse);
    INFO("worse measure " << spmhd::diagnostics::divb_error(worse.particles()).mean);
    REQUIRE(r.stop());
    CHECK_THAT(r.events[0].message, Contains("exceeds divb_stop"));
    // with cleaning off the measure stays: the stop repeats on every check while it holds
    CHECK(guard.check(worse).stop());
}

TEST_CASE("RunGuard: energy drift beyond the threshold warns once", "[guards][energy]") {
    auto sys = sod_tube();
    GuardLimits lim;
    lim.energy_warn = 1e-3;
    RunGuard guard(lim);
    guard.start(sys);
    spmhd::Leapfrog stepper;
    stepper.step(sys);
    CHECK(guard.check(sys).events.empty());
    for (spmhd::index_t a = 0; a < sys.particles().size(); ++a) sys.particles().u[a] *= 1.01;  // heat from nowhere
    const auto r = guard.check(sys);
    REQUIRE(r.level == GuardLevel::warning);
    CHECK(r.events[0].guard == "energy");
    CHECK(r.events[0].value > 5e-3);
    CHECK(guard.check(sys).events.empty());
}

TEST_CASE("RunGuard: limits out of range are refused by name", "[guards][validate]") {
    GuardLimits lim;
    lim.dt_collapse = 1.0;
    CHECK_THROWS_WITH(RunGuard(lim), Contains("dt_collapse = 1"));
    lim = GuardLimits{};
    lim.divb_stop = 0.01;  // below divb_warn
    CHECK_THROWS_AS(RunGuard(lim), spmhd::InputError);
    lim = GuardLimits{};
    lim.energy_warn = -1;
    CHECK_THROWS_WITH(RunGuard(lim), Contains("energy_warn"));
}

TEST_CASE("negative internal energy stops the run naming the particle", "[guards][energy]") {
    // cold gas (u = 1e-4, Mach ~ 100) streaming apart at x = 0.5, stepped at 10x the Courant limit: the P dV work overshoots
    // and u goes negative; either the state check after the step names u, or, if it happened in the first
    // half-kick, the sound speed sqrt(u) is NaN and the rate check names the particle's non-finite v_sig
    const spmhd::test::FpeTrapsOff no_traps;  // the overshoot makes sqrt(u < 0) = NaN on purpose
    Sod phys;  // with viscosity: the streams also collide across the periodic boundary
    auto sys = line(phys, [](double x) { return x < 0.5 ? -1.0 : 1.0; }, 1e-4);
    spmhd::Leapfrog stepper;
    std::string what;
    try {
        for (int i = 0; i < 200; ++i) stepper.do_step(sys, 10 * sys.timestep());
    } catch (const spmhd::PhysicsError& e) {
        what = e.what();
    }
    INFO("message: " << what);
    REQUIRE(!what.empty());
    CHECK_THAT(what, Contains("particle ") && (Contains("internal energy u = -") || Contains("non-finite rate")));
    // the same run at the Courant step survives
    auto ok = line(phys, [](double x) { return x < 0.5 ? -1.0 : 1.0; }, 1e-4);
    CHECK_NOTHROW(spmhd::time::integrate_until(stepper, ok, 0.05));
}

TEST_CASE("an h iteration that stops converging during a run names the particle, neighbours and h history", "[guards][density]") {
    auto sys = line(Gas1{}, [](double) { return 0.0; }, 1.0);
    spmhd::Leapfrog stepper;
    stepper.step(sys);
    // one iteration allowed, and the particles moved off the lattice: the first Newton step cannot converge
    sys.physics().max_h_iterations = 1;
    for (spmhd::index_t a = 0; a < sys.particles().size(); a += 2) sys.particles().x(a, 0) += 0.3 / 64;
    std::string what;
    try {
        stepper.step(sys);
    } catch (const spmhd::PhysicsError& e) {
        what = e.what();
    }
    INFO("message: " << what);
    REQUIRE(!what.empty());
    CHECK_THAT(what, Contains("smoothing length of particle") && Contains("did not converge") &&
                         Contains("candidate neighbours") && Contains("last h values"));
}
