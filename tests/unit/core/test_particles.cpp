// SPDX-License-Identifier: MIT
// ParticleData: fields a solver never reads are released (0 rows) and come back as zeros on resize.
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

TEST_CASE("ParticleData: released fields have no rows, and resize gives them back as zeros", "[particles]") {
    spmhd::ParticleData<3, 3> ps;
    ps.resize(5);
    ps.euler_alpha.setConstant(2.0);
    ps.J.setConstant(3.0);
    ps.release_euler_potentials();
    ps.release_nonideal_fields();
    CHECK(ps.euler_alpha.rows() == 0);
    CHECK(ps.euler_beta.rows() == 0);
    CHECK(ps.J.rows() == 0);
    CHECK(ps.eta.rows() == 0);
    CHECK(ps.x.rows() == 5);
    ps.resize(7);
    REQUIRE(ps.euler_alpha.rows() == 7);
    REQUIRE(ps.J.rows() == 7);
    CHECK((ps.euler_alpha == 0).all());
    CHECK((ps.euler_beta == 0).all());
    CHECK((ps.J == 0).all());
    CHECK((ps.D == 0).all());
}

TEST_CASE("System: a solver without Euler potentials releases them, and another System accepts its particles",
          "[particles]") {
    using Gas = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas>;
    spmhd::ParticleData<2, 2> ps;
    const int nx = 8;
    spmhd::setup::add_lattice(ps, spmhd::Vec<2>::Zero(), std::array<spmhd::index_t, 2>{nx, nx},
                              spmhd::Vec<2>::Constant(1.0 / nx), 1.0 / (nx * nx), 1.0, 1.0, Gas{}.hfact);
    const auto box = spmhd::Box<2>::fully_periodic(spmhd::Vec<2>::Zero(), spmhd::Vec<2>::Ones());
    spmhd::System<Gas> first(Gas{}, box, ps);
    CHECK(first.particles().euler_alpha.rows() == 0);
    spmhd::System<Gas> second(Gas{}, box, first.particles());
    CHECK(second.particles().rho.isApprox(first.particles().rho));
}
