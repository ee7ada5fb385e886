// SPDX-License-Identifier: MIT
// Set-up validation (core/validate.hpp, called by System's constructor): every bad input is an InputError (a
// std::invalid_argument: exit status 2 in the drivers) that names the particle or parameter and the value.
#include <catch2/catch.hpp>

#include "support/fpe.hpp"

#include <spmhd/spmhd.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace {
using Catch::Contains;
using Gas1 = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;
using Iso1 = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::Isothermal>;
using Gas2 = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;
using Mhd1 = spmhd::MHD<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                        spmhd::dissipation::Viscosity<spmhd::switches::Constant>, spmhd::dissipation::Conductivity,
                        spmhd::dissipation::Resistivity<spmhd::resistivity::Constant>>;
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

/// 32 particles, rho = 1, u = 1, on the periodic unit interval.
template <int Dim = 1, int VDim = Dim>
spmhd::ParticleData<Dim, VDim> lattice(spmhd::index_t nx = 32) {
    spmhd::ParticleData<Dim, VDim> ps;
    std::array<spmhd::index_t, Dim> n{};
    n.fill(nx);
    spmhd::setup::add_lattice(ps, spmhd::Vec<Dim>::Zero(), n, spmhd::Vec<Dim>::Constant(1.0 / double(nx)),
                              std::pow(1.0 / double(nx), Dim), 1.0, 1.0, 1.2);
    return ps;
}
template <int Dim>
spmhd::Box<Dim> unit_periodic() { return spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones()); }

/// Build a System from mutated particles; it must throw an InputError whose message contains every fragment.
template <class Phys, class Mutate>
void refused(Mutate&& mutate, std::initializer_list<const char*> fragments, Phys phys = {}) {
    auto ps = lattice<Phys::dim, Phys::vdim>();
    auto box = unit_periodic<Phys::dim>();
    mutate(ps, box);
    std::string what;
    try {
        spmhd::System<Phys> sys(phys, box, ps);
    } catch (const spmhd::InputError& e) {
        what = e.what();
    }
    INFO("message: " << what);
    REQUIRE(!what.empty());
    for (const char* f : fragments) CHECK_THAT(what, Contains(f));
}

/// A bad parameter: std::invalid_argument (the policies' own validate()) naming it.
template <class Phys>
void bad_parameter(const Phys& phys, const char* name) {
    CHECK_THROWS_AS(spmhd::System<Phys>(phys, unit_periodic<Phys::dim>(), lattice<Phys::dim, Phys::vdim>()),
                    std::invalid_argument);
    CHECK_THROWS_WITH(spmhd::System<Phys>(phys, unit_periodic<Phys::dim>(), lattice<Phys::dim, Phys::vdim>()),
                      Contains(name));
}
}  // namespace

TEST_CASE("non-finite and out-of-range particle fields are refused by particle and value", "[validate][errors]") {
    const spmhd::test::FpeTrapsOff no_traps;  // NaN and inf fed on purpose
    refused<Gas1>([](auto& ps, auto&) { ps.m[7] = 0; }, {"particle 7", "mass m = 0"});
    refused<Gas1>([](auto& ps, auto&) { ps.m[7] = -2; }, {"particle 7", "mass m = -2"});
    refused<Gas1>([](auto& ps, auto&) { ps.m[7] = inf; }, {"particle 7", "mass m = inf"});
    refused<Gas1>([](auto& ps, auto&) { ps.h[7] = 0; }, {"particle 7", "smoothing length h = 0"});
    refused<Gas1>([](auto& ps, auto&) { ps.h[7] = qnan; }, {"particle 7", "smoothing length h = nan"});
    refused<Gas1>([](auto& ps, auto&) { ps.u[7] = -0.25; }, {"particle 7", "internal energy u = -0.25", ">= 0"});
    refused<Gas1>([](auto& ps, auto&) { ps.u[7] = qnan; }, {"particle 7", "internal energy u = nan"});
    refused<Gas1>([](auto& ps, auto&) { ps.rho[7] = -1; }, {"particle 7", "density rho = -1"});
    refused<Gas1>([](auto& ps, auto&) { ps.rho[7] = inf; }, {"particle 7", "density rho = inf"});
    refused<Gas1>([](auto& ps, auto&) { ps.fixed[7] = 1; ps.rho[7] = 0; }, {"particle 7", "(fixed particle) density rho = 0"});
    refused<Gas1>([](auto& ps, auto&) { ps.x(7, 0) = qnan; }, {"particle 7", "non-finite position"});
    refused<Gas1>([](auto& ps, auto&) { ps.v(7, 0) = -inf; }, {"particle 7", "non-finite velocity", "-inf"});
    refused<Gas1>([](auto& ps, auto&) { ps.alpha[7] = -0.1; }, {"particle 7", "viscosity parameter alpha = -0.1"});
    refused<Mhd1>([](auto& ps, auto&) { ps.B(7, 2) = qnan; }, {"particle 7", "non-finite magnetic field"});
    refused<Mhd1>([](auto& ps, auto&) { ps.alphaB[7] = -1; }, {"particle 7", "alphaB = -1"});
    refused<Mhd1>([](auto& ps, auto&) { ps.psi[7] = inf; }, {"particle 7", "cleaning field psi = inf"});
    // a field with the wrong number of rows (a hand-built ParticleData), and no particles at all
    refused<Gas1>([](auto& ps, auto&) { ps.u.conservativeResize(31); }, {"field u has 31 rows for 32 particles"});
    refused<Gas1>([](auto& ps, auto&) { ps.resize(0); }, {"no particles"});
}

TEST_CASE("u < 0 is refused only where the EOS evolves the energy", "[validate][errors]") {
    auto ps = lattice();
    ps.u[3] = -1;  // an isothermal EOS ignores u
    CHECK_NOTHROW(spmhd::System<Iso1>(Iso1{}, unit_periodic<1>(), ps));
    CHECK_THROWS_AS(spmhd::System<Gas1>(Gas1{}, unit_periodic<1>(), ps), spmhd::InputError);
}

TEST_CASE("duplicate positions are refused, also when wrapping makes them coincide", "[validate][errors]") {
    refused<Gas1>([](auto& ps, auto&) { ps.x(20, 0) = ps.x(4, 0); }, {"particles 4 and 20 have the same position"});
    refused<Gas1>([](auto& ps, auto&) { ps.x(20, 0) = ps.x(4, 0) + 1.0; }, {"particles 4 and 20 have the same position"});
    refused<Gas2>([](auto& ps, auto&) { ps.x.row(1000) = ps.x.row(17); }, {"particles 17 and 1000 have the same position"});
    // distinct in one coordinate only: accepted
    auto ps = lattice<2>();
    CHECK_NOTHROW(spmhd::System<Gas2>(Gas2{}, unit_periodic<2>(), ps));
}

TEST_CASE("positions: wrapped into a periodic box (counted per particle), refused outside an open one", "[validate][errors]") {
    auto ps = lattice<2>();
    ps.x(3, 0) += 1.0;
    ps.x(3, 1) -= 1.0;  // one particle, two coordinates: counted once
    ps.x(9, 1) += 3.0;
    spmhd::System<Gas2> sys(Gas2{}, unit_periodic<2>(), ps);
    CHECK(sys.wrapped_at_setup() == 2);
    CHECK(sys.particles().x(9, 1) == Approx(lattice<2>().x(9, 1)));

    auto open_box = [](auto&, auto& box) { box.periodic[0] = false; box.lo[0] = 0.0; box.hi[0] = 1.0; };
    refused<Gas1>([&](auto& ps1, auto& box) { open_box(ps1, box); ps1.x(12, 0) = 1.5; },
                  {"particle 12 is outside the open box in direction 0", "x = 1.5", "[0, 1]"});
    refused<Gas1>([&](auto& ps1, auto& box) { open_box(ps1, box); ps1.x(0, 0) = -1e-9; }, {"particle 0 is outside"});
    auto flat = unit_periodic<1>();
    flat.hi[0] = flat.lo[0];  // Box::validate: a std::invalid_argument naming the direction
    CHECK_THROWS_AS(spmhd::System<Gas1>(Gas1{}, flat, lattice()), std::invalid_argument);
    CHECK_THROWS_WITH(spmhd::System<Gas1>(Gas1{}, flat, lattice()), Contains("need finite lo < hi in direction 0"));
}

TEST_CASE("a kernel wider than half the periodic box is bad input, not a physical failure", "[validate][errors]") {
    // 4 particles across the unit box: R h = 2 x 1.2/4 = 0.6 > 0.5
    spmhd::ParticleData<1> ps = lattice(4);
    CHECK_THROWS_AS(spmhd::System<Gas1>(Gas1{}, unit_periodic<1>(), ps), spmhd::InputError);
    CHECK_THROWS_WITH(spmhd::System<Gas1>(Gas1{}, unit_periodic<1>(), ps),
                      Contains("particle 0") && Contains("wider than half the periodic box length 1"));
    // h given small, but the h iteration drives it wider than the box allows: also an InputError at set-up
    ps.h.setConstant(0.05);
    CHECK_THROWS_AS(spmhd::System<Gas1>(Gas1{}, unit_periodic<1>(), ps), spmhd::InputError);
    CHECK_THROWS_WITH(spmhd::System<Gas1>(Gas1{}, unit_periodic<1>(), ps),
                      Contains("initial state cannot be evolved") && Contains("half the periodic box"));
}

TEST_CASE("policy parameters out of range are refused by name", "[validate][errors]") {
    Gas1 p;
    p.courant = 1.0;
    bad_parameter(p, "courant");
    p = Gas1{};
    p.courant = -0.1;
    bad_parameter(p, "courant");
    p = Gas1{};
    p.hfact = 0.5;  // the cubic spline's hfact is 1.2: sensible range [0.6, 2.4]
    bad_parameter(p, "hfact");
    p = Gas1{};
    p.hfact = 3.0;
    bad_parameter(p, "hfact");
    p = Gas1{};
    p.force_factor = 1.5;
    bad_parameter(p, "force_factor");
    p = Gas1{};
    p.h_tolerance = 0;
    bad_parameter(p, "h_tolerance");
    p = Gas1{};
    p.max_h_iterations = 0;
    bad_parameter(p, "max_h_iterations");
    p = Gas1{};
    p.eos.gamma = 1.0;
    bad_parameter(p, "gamma");

    Mhd1 m;
    std::get<0>(m.terms).alpha_switch.alpha = -0.5;
    bad_parameter(m, "alpha = -0.5");
    m = Mhd1{};
    std::get<0>(m.terms).beta = -1;
    bad_parameter(m, "beta");
    m = Mhd1{};
    std::get<1>(m.terms).alpha_u = -1;
    bad_parameter(m, "alpha_u");
    m = Mhd1{};
    std::get<2>(m.terms).alpha_switch.alpha_B = -1;
    bad_parameter(m, "alpha_B");
    m = Mhd1{};
    m.divb().sigma = -1;
    bad_parameter(m, "sigma");
}
