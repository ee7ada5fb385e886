// SPDX-License-Identifier: MIT
// The standing isothermal C-shock of ambipolar diffusion (Mac Low et al. 1995; Wurster, Price & Ayliffe 2014,
// section 4.3; setup/c_shock.hpp) against its semi-analytic ODE profile.
//
// What this test does, honestly: the particles START ON the ODE profile (setup::CShockStart::profile) and the
// test checks that the SPMHD equations hold it as their steady state, to 3 per cent at every particle, for
// t = 3 (the inflow moves 15 upstream spacings' worth of gas through the precursor).  It does not show that the
// profile forms from the jump.  Forming it from the jump (CShockStart::jump) was tried at nx = 5: without
// viscosity the rates go non-finite at t ~ 0.03; with Cullen-Dehnen viscosity the run needs ~1.4e4 steps per
// unit time and the density overshoots by a factor ~100 at the jump at t = 0.5, so the relaxation (several
// flow times through the 4.4-wide shock, t ~ 20-30) is out of reach of a unit test.
//
// The parabolic ambipolar term is super-timestepped (RKL2): ~1e3 steps to t = 3 instead of the explicit 6e4.
#include <catch2/catch.hpp>

#include <spmhd/setup/c_shock.hpp>
#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace {
namespace ni = spmhd::nonideal;
using A = ni::Ambipolar<ni::AmbipolarIonDensity>;
using Phys = spmhd::MHD<1, spmhd::kernel::QuinticSpline, spmhd::eos::Isothermal, A, ni::SuperTimestepping>;

struct Deviation {
    double rho = 0, vx = 0, By = 0;  ///< max relative deviation over the fluid particles
    double rho_mean = 0;             ///< mean |drho|/rho
    double x_mid = 0;                ///< where the particles' By crosses its midpoint (exact: 0)
    int count = 0;
};

/// Run the default shock of setup::CShock (M_A = 5, theta = 45 deg, c_s = 0.1, rho_i = rho^0.5) to t_end at
/// nx particles per unit length upstream and compare every fluid particle within one unit of the shock
/// structure with the profile at its position (the shock frame: no shift is applied).
Deviation run(int nx, double t_end) {
    const spmhd::setup::CShock shock;
    Phys phys;
    auto& c = std::get<A>(phys.terms).coefficient;
    c.gamma_AD = shock.gamma_AD;
    c.C = shock.C;
    c.exponent = shock.exponent;
    const spmhd::setup::CShockProfile prof(shock);
    const double upstream = std::max(-prof.x_start(), 0.0) + 2.0 + shock.v0 * t_end;
    const double downstream = prof.x_end() + 4.0 + shock.vx(prof.By_downstream()) * t_end;
    auto sys = spmhd::setup::c_shock(phys, prof, nx, upstream, downstream);
    spmhd::SuperTimestepLeapfrog stepper;
    spmhd::time::integrate_until(stepper, sys, t_end);

    Deviation d;
    const auto& ps = sys.particles();
    const double half = 0.5 * (shock.By0() + prof.By_downstream());
    double xp = 0, bp = 0;
    bool have = false, crossed = false;
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        if (ps.is_fixed(a)) continue;
        const double x = ps.x(a, 0), By = ps.B(a, 1);
        if (!crossed && have && bp < half && By >= half) {  // particles keep their order in 1D
            d.x_mid = xp + (half - bp) / (By - bp) * (x - xp);
            crossed = true;
        }
        xp = x;
        bp = By;
        have = true;
        if (x < prof.x_start() - 1 || x > prof.x_end() + 1) continue;
        const double er = std::abs(ps.rho[a] - prof.rho(x)) / prof.rho(x);
        d.rho = std::max(d.rho, er);
        d.vx = std::max(d.vx, std::abs(ps.v(a, 0) - prof.vx(x)) / prof.vx(x));
        d.By = std::max(d.By, std::abs(ps.B(a, 1) - prof.By(x)) / prof.By(x));
        d.rho_mean += er;
        ++d.count;
    }
    d.rho_mean /= std::max(d.count, 1);
    if (!crossed) d.x_mid = std::numeric_limits<double>::quiet_NaN();
    return d;
}
}  // namespace

TEST_CASE("the standing C-shock stays within 3 per cent of its ODE profile at every particle", "[nonideal][c_shock][slow]") {
    const Deviation coarse = run(5, 3.0), fine = run(10, 3.0);
    INFO("nx = 5:  max |drho|/rho = " << coarse.rho << " (mean " << coarse.rho_mean << "), max |dvx|/vx = " << coarse.vx
                                      << ", max |dBy|/By = " << coarse.By << ", By midpoint at " << coarse.x_mid);
    INFO("nx = 10: max |drho|/rho = " << fine.rho << " (mean " << fine.rho_mean << "), max |dvx|/vx = " << fine.vx
                                      << ", max |dBy|/By = " << fine.By << ", By midpoint at " << fine.x_mid << " over "
                                      << fine.count << " particles");
    REQUIRE(fine.count > 200);  // the whole structure (precursor to downstream plateau) is sampled
    CHECK(fine.rho < 0.03);
    CHECK(fine.vx < 0.03);
    CHECK(fine.By < 0.03);
    CHECK(fine.rho_mean < 2e-3);
    // the shock stands still (the pistons carry the same mass flux in and out)
    CHECK(std::abs(fine.x_mid) < 0.02);
    // and the deviation is discretisation error: it falls by more than 2 when the spacing halves (measured ~4)
    CHECK(fine.By < 0.5 * coarse.By);
    CHECK(fine.rho_mean < 0.5 * coarse.rho_mean);
}
