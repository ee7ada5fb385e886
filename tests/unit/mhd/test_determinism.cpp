// SPDX-License-Identifier: MIT
// Determinism of full MHD steps (viscosity with the Cullen-Dehnen switch, conductivity, Tricco-Price resistivity,
// variable-speed constrained cleaning; and a second set with the Ohmic, Hall and ambipolar terms): every evolved and
// derived field, the time step and the global totals are bitwise identical on a rerun and for 1 and 2 threads.
// Each particle sums only its own neighbours in the list's fixed order and the reductions run in index order
// (hydro/forces.hpp, diagnostics/conservation.hpp), so the thread count cannot change a single bit.
#include <catch2/catch.hpp>

#include "support/same_bits.hpp"

#include <spmhd/spmhd.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {
using spmhd::test::same_bits;
namespace ni = spmhd::nonideal;
using K = spmhd::kernel::CubicSpline;
using E = spmhd::eos::IdealGas;
using Dissipative = spmhd::MHD<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                               spmhd::dissipation::Conductivity,
                               spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                               spmhd::divb::ConstrainedVariableSpeed>;
using NonIdeal = spmhd::MHD<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                            spmhd::divb::ConstrainedVariableSpeed, ni::Ohmic<>, ni::Hall<>, ni::Ambipolar<ni::Constant>>;

template <class Phys>
Phys physics() {
    Phys p;
    p.eos.gamma = 5.0 / 3.0;
    if constexpr (std::is_same_v<Phys, NonIdeal>) {
        std::get<ni::Ohmic<>>(p.terms).coefficient.eta = 2e-3;
        std::get<ni::Hall<>>(p.terms).coefficient.eta = 2e-3;
        std::get<ni::Ambipolar<ni::Constant>>(p.terms).coefficient.eta = 2e-3;
    }
    return p;
}

/// The Orszag-Tang vortex (24 particles across, hexagonal lattice) after 15 leapfrog steps with `threads` threads.
template <class Phys>
spmhd::System<Phys> run(int threads) {
#ifdef _OPENMP
    const int old = omp_get_max_threads();
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    auto sys = spmhd::setup::orszag_tang(physics<Phys>(), 24);
    spmhd::Leapfrog stepper;
    for (int i = 0; i < 15; ++i) stepper.step(sys);
#ifdef _OPENMP
    omp_set_num_threads(old);
#endif
    return sys;
}

template <class Sys>
void require_identical(const Sys& s1, const Sys& s2) {
    const auto& p = s1.particles();
    const auto& q = s2.particles();
    CHECK(s1.time() == s2.time());
    CHECK(s1.timestep() == s2.timestep());
#define SPMHD_SAME(field) CHECK(same_bits(p.field, q.field))
    SPMHD_SAME(x); SPMHD_SAME(v); SPMHD_SAME(u); SPMHD_SAME(h); SPMHD_SAME(rho); SPMHD_SAME(omega);
    SPMHD_SAME(P); SPMHD_SAME(a); SPMHD_SAME(du); SPMHD_SAME(divv); SPMHD_SAME(alpha); SPMHD_SAME(vsig);
    SPMHD_SAME(B); SPMHD_SAME(Bevol); SPMHD_SAME(dBevol); SPMHD_SAME(divB); SPMHD_SAME(alphaB);
    SPMHD_SAME(psi); SPMHD_SAME(dpsi); SPMHD_SAME(ch); SPMHD_SAME(J); SPMHD_SAME(D);
#undef SPMHD_SAME
    const auto t1 = spmhd::diagnostics::totals(p), t2 = spmhd::diagnostics::totals(q);
    CHECK(t1.etot == t2.etot);
    CHECK(t1.emag == t2.emag);
    CHECK((t1.momentum.array() == t2.momentum.array()).all());
    CHECK(s1.cleaning_energy() == s2.cleaning_energy());
    CHECK(spmhd::diagnostics::divb_error(p).max == spmhd::diagnostics::divb_error(q).max);
}
}  // namespace

TEMPLATE_TEST_CASE("full MHD steps are bitwise identical on a rerun and for 1 and 2 threads", "[determinism][mhd]",
                   Dissipative, NonIdeal) {
    const auto a = run<TestType>(1);
    SECTION("rerun, one thread") { require_identical(a, run<TestType>(1)); }
    SECTION("two threads") {
#ifdef _OPENMP
        require_identical(a, run<TestType>(2));
#else
        WARN("built without OpenMP: only one thread to compare");
#endif
    }
    // the run did something: the switches moved and the field is not divergence-free to round-off
    if constexpr (std::is_same_v<TestType, Dissipative>) CHECK(a.particles().alphaB.maxCoeff() > 0);
    else CHECK(a.particles().D.abs().maxCoeff() > 0);
    CHECK(a.particles().alpha.maxCoeff() > 0);
    CHECK(spmhd::diagnostics::divb_error(a.particles()).max > 0);
}
