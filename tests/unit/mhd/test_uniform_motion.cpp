// SPDX-License-Identifier: MIT
// SWIFT-style consistency: uniform motion of a uniform magnetised lattice that straddles the periodic boundaries.
// Every pair has v_ab = 0 exactly, so everything that depends on it is exactly zero (div v, the shear, du/dt,
// d(B/rho)/dt, the viscous and resistive terms) and the rates are bitwise those of the lattice at rest (Galilean
// invariance, also through the minimum image); the pressure + magnetic force, div B and the cleaning rate of a
// uniform lattice cancel to round-off.  (Uniform advection over 50 steps: test_mhd_conservation.cpp.)
#include <catch2/catch.hpp>

#include "support/same_bits.hpp"

#include <spmhd/spmhd.hpp>

namespace {
using spmhd::test::same_bits;
using Phys = spmhd::MHD<2, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas,
                        spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity,
                        spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                        spmhd::divb::ConstrainedVariableSpeed>;

/// 20^2 particles, the lattice shifted by 0.37 spacings so that it is cut by the box edges, uniform rho, u, B, v.
spmhd::System<Phys> lattice(const spmhd::Vec<3>& v0) {
    const int nx = 20;
    const double dx = 1.0 / nx;
    Phys phys;
    phys.eos.gamma = 5.0 / 3.0;
    spmhd::ParticleData<2, 3> ps;
    spmhd::setup::add_lattice(ps, spmhd::Vec<2>(0.63 * dx - 0.5, 0.37 * dx - 0.5), std::array<spmhd::index_t, 2>{nx, nx},
                              spmhd::Vec<2>::Constant(dx), dx * dx, 1.0, 1.0, phys.hfact);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        ps.v.row(a) = v0.transpose().array();
        ps.B.row(a) << 0.7, -0.3, 0.2;
    }
    // box [-0.4, 0.6)^2: the lattice starts at -0.5 + 0.6 dx, so its first rows are wrapped in at set-up
    return spmhd::System<Phys>(phys, spmhd::Box<2>::fully_periodic(spmhd::Vec<2>::Constant(-0.4), spmhd::Vec<2>::Constant(0.6)),
                               ps);
}
}  // namespace

TEST_CASE("uniform motion across periodic boundaries: exactly the rates at rest", "[mhd][pair][galilean]") {
    const auto moving = lattice(spmhd::Vec<3>(0.37, -0.21, 0.13)), still = lattice(spmhd::Vec<3>::Zero());
    const auto& p = moving.particles();
    const auto& q = still.particles();
    CHECK(moving.wrapped_at_setup() > 0);  // the lattice really crosses the box edges
    // exactly zero where only differences of v and B enter
    CHECK((p.divv == 0).all());
    CHECK((p.du == 0).all());
    CHECK((p.dBevol == 0).all());
    // B = rho (B/rho) is uniform only to round-off (rho is an SPH sum), so div B and the cleaning rate are ~1e-15
    CHECK((p.h * p.divB.abs()).maxCoeff() < 1e-13);
    CHECK(p.dpsi.abs().maxCoeff() < 1e-12);
    CHECK((p.shear2 == 0).all());
    // the same bits as at rest
    CHECK(same_bits(p.a, q.a));
    CHECK(same_bits(p.rho, q.rho));
    CHECK(same_bits(p.h, q.h));
    CHECK(moving.timestep() == still.timestep());
    // the force of the uniform lattice cancels to round-off: |a| <~ 1e-13 of the magnetic pressure force scale
    const double scale = 0.5 * (0.7 * 0.7 + 0.3 * 0.3 + 0.2 * 0.2) / p.h[0];
    INFO("max |a| = " << p.a.abs().maxCoeff() << ", scale B^2/(2 rho h) = " << scale);
    CHECK(p.a.abs().maxCoeff() < 1e-12 * scale);
}
