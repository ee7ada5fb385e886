// SPDX-License-Identifier: MIT
// Phantom-style derivative tests: the SPMHD operators on a periodic 2D lattice (3 vector components) carrying sine
// waves, against the exact derivatives, at two resolutions.  Fields (A = b = 0.05):
//   v = (A sin 2pi x + A cos 2pi y,  A sin 2pi y,  A cos 2pi x)
//   B = (1 + b sin 2pi x + b cos 2pi y,  0.5 + b sin 2pi y,  b cos 2pi x)   (div B != 0 on purpose)
//   rho = 1, u = 1 + eps sin 2pi y, so P = (gamma - 1) u varies along y only.
// Exact (rho = 1): div v, tr(S S^T) of the traceless symmetric velocity gradient (the library computes the shear,
// not curl v), div B, curl B = J (the non-ideal current, computed with a zero Ohmic coefficient), the induction
// d(B/rho)/dt = (B.grad) v / rho, and the acceleration with the Borve correction
//   a = [ -grad P + (B.grad) B - grad B^2/2 ] / rho   (the Maxwell-stress force minus B div B / rho).
// Each error is an L2 norm over the particles, relative to the amplitude of the exact field; on a lattice the
// SPH operators are second order in h, so the test asks for order > 1.8 and a small error at nx = 64.
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

namespace {
constexpr double two_pi = 2 * std::numbers::pi;
constexpr double A = 0.05, b = 0.05, eps = 0.1, gamma_ = 5.0 / 3.0;
using Phys = spmhd::MHD<2, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas, spmhd::divb::None,
                        spmhd::nonideal::Ohmic<>>;  // eta = 0: only to have J = curl B computed

using M32 = Eigen::Matrix<double, 3, 2>;  // d f_i / d x_j
spmhd::Vec<3> v_of(double x, double y) {
    return {A * std::sin(two_pi * x) + A * std::cos(two_pi * y), A * std::sin(two_pi * y), A * std::cos(two_pi * x)};
}
M32 grad_v(double x, double y) {
    M32 g;
    g << two_pi * A * std::cos(two_pi * x), -two_pi * A * std::sin(two_pi * y),  //
        0, two_pi * A * std::cos(two_pi * y),                                   //
        -two_pi * A * std::sin(two_pi * x), 0;
    return g;
}
spmhd::Vec<3> B_of(double x, double y) {
    return {1 + b * std::sin(two_pi * x) + b * std::cos(two_pi * y), 0.5 + b * std::sin(two_pi * y),
            b * std::cos(two_pi * x)};
}
M32 grad_B(double x, double y) {
    M32 g;
    g << two_pi * b * std::cos(two_pi * x), -two_pi * b * std::sin(two_pi * y),  //
        0, two_pi * b * std::cos(two_pi * y),                                   //
        -two_pi * b * std::sin(two_pi * x), 0;
    return g;
}

/// Relative L2 errors of each operator on an nx^2 lattice.
std::map<std::string, double> errors(int nx) {
    Phys phys;
    phys.eos.gamma = gamma_;
    phys.h_tolerance = 1e-10;  // h uniform to round-off on the lattice
    spmhd::ParticleData<2, 3> ps;
    const double dx = 1.0 / nx;
    spmhd::setup::add_lattice(ps, spmhd::Vec<2>::Constant(0.5 * dx), std::array<spmhd::index_t, 2>{nx, nx},
                              spmhd::Vec<2>::Constant(dx), dx * dx, 1.0, 1.0, phys.hfact);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        const double x = ps.x(a, 0), y = ps.x(a, 1);
        ps.v.row(a) = v_of(x, y).transpose().array();
        ps.B.row(a) = B_of(x, y).transpose().array();
        ps.u[a] = 1 + eps * std::sin(two_pi * y);
    }
    spmhd::System<Phys> sys(phys, spmhd::Box<2>::fully_periodic(spmhd::Vec<2>::Zero(), spmhd::Vec<2>::Ones()), ps);
    const auto& p = sys.particles();

    std::map<std::string, double> sum, scale;
    auto add = [&](const std::string& name, double num, double exact) {
        sum[name] += (num - exact) * (num - exact);
        scale[name] += exact * exact;
    };
    for (spmhd::index_t a = 0; a < p.size(); ++a) {
        const double x = p.x(a, 0), y = p.x(a, 1);
        const M32 gv = grad_v(x, y), gB = grad_B(x, y);
        const spmhd::Vec<3> B = B_of(x, y);
        add("div v", p.divv[a], gv(0, 0) + gv(1, 1));
        const Eigen::Matrix2d G = gv.topRows<2>();
        const double div = G.trace();
        const Eigen::Matrix2d S = 0.5 * (G + G.transpose()) - 0.5 * div * Eigen::Matrix2d::Identity();
        add("shear tr(S S^T)", p.shear2[a], (S.array() * S.array()).sum());
        add("div B", p.divB[a], gB(0, 0) + gB(1, 1));
        const spmhd::Vec<3> curlB(gB(2, 1), -gB(2, 0), gB(1, 0) - gB(0, 1));
        for (int k = 0; k < 3; ++k) add("curl B", p.J(a, k), curlB[k]);
        const spmhd::Vec<3> induction = gv * B.head<2>();  // (B.grad) v, rho = 1
        for (int k = 0; k < 3; ++k) add("d(B/rho)/dt", p.dBevol(a, k), induction[k]);
        const spmhd::Vec<3> BgradB = gB * B.head<2>();
        spmhd::Vec<3> force = BgradB;
        force.head<2>() -= gB.transpose() * B;                               // - grad B^2/2
        force[1] -= (gamma_ - 1) * eps * two_pi * std::cos(two_pi * y);      // - grad P
        spmhd::Vec<3> magnetic = BgradB;
        magnetic.head<2>() -= gB.transpose() * B;
        for (int k = 0; k < 3; ++k) add("acceleration", p.a(a, k), force[k]);
        // the pressure part alone, from the y component where it acts (the magnetic part is known exactly)
        add("pressure force", p.a(a, 1) - magnetic[1], force[1] - magnetic[1]);
    }
    std::map<std::string, double> rel;
    for (const auto& [name, s] : sum) rel[name] = std::sqrt(s / scale[name]);
    return rel;
}
}  // namespace

TEST_CASE("SPMHD derivatives on a sine-wave lattice converge at second order", "[mhd][derivatives][convergence]") {
    const auto coarse = errors(32), fine = errors(64);
    // bounds on the relative L2 error at nx = 64: about twice the values measured with the quintic spline,
    // hfact 1 (nx = 32 -> 64: div v, div B, curl B 9.3e-3 -> 2.3e-3; d(B/rho)/dt 9.3e-3 -> 2.4e-3;
    // acceleration 9.5e-3 -> 2.4e-3; its pressure part 1.2e-2 -> 3.0e-3; shear 1.8e-2 -> 4.6e-3)
    const std::map<std::string, double> bound{
        {"div v", 5e-3},        {"shear tr(S S^T)", 1e-2}, {"div B", 5e-3},          {"curl B", 5e-3},
        {"d(B/rho)/dt", 5e-3},  {"acceleration", 5e-3},    {"pressure force", 6e-3},
    };
    for (const auto& [name, max_error] : bound) {
        const double order = std::log(coarse.at(name) / fine.at(name)) / std::log(2.0);
        INFO(name << ": relative L2 error " << coarse.at(name) << " (nx = 32) -> " << fine.at(name)
                  << " (nx = 64), order " << order);
        CHECK(fine.at(name) < max_error);
        CHECK(order > 1.8);
    }
}
