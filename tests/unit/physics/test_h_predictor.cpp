// SPDX-License-Identifier: MIT
// System::drift's prediction of h: d ln h/dt = div v / d integrated to second order with div v at the drift's
// midpoint (from d(div v)/dt between the last two density passes), and the bookkeeping of that rate.
#include <catch2/catch.hpp>

#include "support/periodic_lattice.hpp"

#include <spmhd/spmhd.hpp>

#include <cmath>

namespace {
using Phys = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;

/// A jittered periodic lattice in ballistic compression and expansion, v = A (sin 2 pi x, 1/2 sin 2 pi y): along each
/// particle's path D(div v)/Dt = -tr(grad v grad v) != 0, so a first-order predictor errs by O(dt^2) a drift.
spmhd::System<Phys> compressing_box() {
    Phys phys;
    phys.h_tolerance = 1e-11;  // the converged h, the yardstick, exact to far below the errors measured
    const double A = 0.1, two_pi = 2 * 3.141592653589793;
    return spmhd::test::periodic_lattice(
        phys, 32, 0.05,
        [&](const spmhd::Vec<2>& x) {
            return spmhd::Vec<2>(A * std::sin(two_pi * x[0]), 0.5 * A * std::sin(two_pi * x[1]));
        },
        [](const spmhd::Vec<2>&) { return 1.0; });
}

/// max_a |ln(h_predicted / h_converged)| over one drift of dt followed by the density pass.
double prediction_error(spmhd::System<Phys>& sys, double dt) {
    sys.drift(dt);
    const auto predicted = sys.particles().h;
    sys.compute_density();
    return (predicted / sys.particles().h).log().abs().maxCoeff();
}
}  // namespace

TEST_CASE("h predicted by the drift: first order on the first drift, second order once d(div v)/dt is known",
          "[physics][h]") {
    const double dt = 0.02;
    double first[2], second[2];  // errors of the first and second drift, at dt and dt/2
    for (int k = 0; k < 2; ++k) {
        auto sys = compressing_box();
        const double step = dt / (1 << k);
        first[k] = prediction_error(sys, step);   // no rate yet: d ln h = dt div v / d, error O(dt^2)
        second[k] = prediction_error(sys, step);  // midpoint div v: error O(dt^3)
    }
    INFO("first drift: " << first[0] << " -> " << first[1] << ", second: " << second[0] << " -> " << second[1]);
    const double order_first = std::log2(first[0] / first[1]), order_second = std::log2(second[0] / second[1]);
    INFO("orders of the local error: " << order_first << ", " << order_second);
    CHECK(first[1] > 1e-7);  // both well above the yardstick's tolerance
    CHECK(second[1] > 1e-9);
    CHECK(order_first == Approx(2.0).margin(0.25));
    CHECK(order_second == Approx(3.0).margin(0.35));
    CHECK(second[0] < 0.1 * first[0]);
}

TEST_CASE("d(div v)/dt is the difference of the last two passes' div v over the time drifted between them",
          "[physics][h]") {
    auto sys = compressing_box();
    const auto& ps = sys.particles();
    CHECK(ps.ddivv_dt.abs().maxCoeff() == 0.0);  // no drift yet
    const auto divv0 = ps.divv;
    sys.drift(0.01);
    sys.drift(0.005);  // two drifts before one pass: their sum is the interval
    sys.compute_density();
    const Eigen::ArrayXd expected = (ps.divv - divv0) / 0.015;
    CHECK((ps.ddivv_dt - expected).abs().maxCoeff() == 0.0);
    CHECK(ps.ddivv_dt.abs().maxCoeff() > 0.1);
    const auto rate = ps.ddivv_dt;
    sys.compute_density();  // a pass without a drift in between keeps the rate
    CHECK((ps.ddivv_dt - rate).abs().maxCoeff() == 0.0);
}

TEST_CASE("a leapfrog step leaves the rate that the Cullen & Dehnen switch reads: div v's change over the step",
          "[physics][h]") {
    using Switched = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                                  spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>>;
    auto sys = spmhd::test::periodic_lattice(
        Switched{}, 16, 0.1,
        [](const spmhd::Vec<2>& x) { return spmhd::Vec<2>(0.2 * std::sin(6.283185307179586 * x[0]), 0.0); },
        [](const spmhd::Vec<2>&) { return 1.0; });
    spmhd::Leapfrog stepper;
    for (int i = 0; i < 3; ++i) {
        const auto divv0 = sys.particles().divv;
        const double dt = sys.timestep();
        stepper.step(sys);
        const auto& ps = sys.particles();
        CHECK((ps.ddivv_dt - (ps.divv - divv0) / dt).abs().maxCoeff() == 0.0);
    }
}

TEST_CASE("a density pass that throws leaves d(div v)/dt zero, not the last pass's div v", "[physics][h]") {
    auto sys = compressing_box();
    const auto& ps = sys.particles();
    sys.drift(0.01);
    sys.compute_density();
    REQUIRE(ps.ddivv_dt.abs().maxCoeff() > 0.1);  // a rate
    sys.drift(0.01);
    sys.physics().max_h_iterations = 1;  // and particles moved off the lattice: one Newton step cannot converge
    for (spmhd::index_t a = 0; a < ps.size(); a += 2) sys.particles().x(a, 0) += 0.3 / 32;
    CHECK_THROWS_AS(sys.compute_density(), spmhd::PhysicsError);
    CHECK(ps.ddivv_dt.abs().maxCoeff() == 0.0);
    sys.physics().max_h_iterations = 50;  // a retry without a drift keeps the zero rate
    sys.compute_density();
    CHECK(ps.ddivv_dt.abs().maxCoeff() == 0.0);
}
