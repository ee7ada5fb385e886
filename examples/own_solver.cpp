// SPDX-License-Identifier: MIT
// own_solver: the README's "write your own solver" tutorial, compiled and run by the driver tests so it cannot rot.
// A user-written kernel composed with shipped policies into a 2D hydro solver, run through the common driver loop
// (which gives it --snapshot-dt, --checkpoint-dt, --restart, --config and --dry-run like every driver).
#include "common/cli.hpp"
#include "common/run.hpp"

#include <spmhd/spmhd.hpp>

#include <cmath>
#include <numbers>

namespace {

/// Step 1, a kernel: the biweight f(q) = (1 - q^2/4)^2 on q < 2, W = sigma_d / h^d f(r/h).
/// Normalisation, from the integral of f over R^d with x = q/2:
///   1D: 4 int_0^1 (1-x^2)^2 dx = 32/15;  2D: 8 pi int_0^1 x (1-x^2)^2 dx = 4 pi/3;
///   3D: 32 pi int_0^1 x^2 (1-x^2)^2 dx = 256 pi/105;  sigma_d is the inverse.
struct Biweight {
    static constexpr double support = 2.0;  // in units of h
    static constexpr double hfact = 1.2;    // h = hfact (m/rho)^(1/d), as for the M4 spline
    template <int Dim>
    static constexpr double sigma = Dim == 1 ? 15.0 / 32.0
                                  : Dim == 2 ? 3.0 / (4.0 * std::numbers::pi)
                                             : 105.0 / (256.0 * std::numbers::pi);
    template <int Dim, class T>
    static constexpr T f(T q) noexcept {
        const T s = T(1) - T(0.25) * q * q;
        return q < T(2) ? s * s : T(0);
    }
    template <int Dim, class T>  // df/dq = -q (1 - q^2/4)
    static constexpr T df(T q) noexcept {
        return q < T(2) ? -q * (T(1) - T(0.25) * q * q) : T(0);
    }
};
static_assert(spmhd::kernel::Kernel<Biweight, 2>, "Biweight must model the kernel concept");

/// Step 2, the composition: dimension, kernel, equation of state, then any dissipation terms.
using Solver = spmhd::Hydro<2, Biweight, spmhd::eos::IdealGas,
                            spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                            spmhd::dissipation::Conductivity>;

/// A check that the kernel is normalised: the 2D integral of W(r, h = 1) by the midpoint rule.
double kernel_integral() {
    const int n = 400;
    const double dr = Biweight::support / n;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double r = (i + 0.5) * dr;
        sum += 2 * std::numbers::pi * r * Biweight::sigma<2> * Biweight::f<2>(r) * dr;
    }
    return sum;
}

}  // namespace

int main(int argc, char** argv) {
    cli::Parser args("own_solver",
                     "Tutorial: a user-written biweight kernel in a 2D hydro solver (Cullen & Dehnen viscosity and\n"
                     "conductivity), run on the Sod shock tube in a thin periodic slab.");
    args.option("nx", "64", "particles per unit length on the dense side")
        .option("tend", "0.2", "end time")
        .option("alpha-max", "1", "alpha_max of the Cullen & Dehnen switch")
        .option("out", "out/own_solver", "output directory (created if missing)");
    return cli::run_main(args, [&] {
        if (!args.parse(argc, argv)) return;
        // Step 3, the parameters: plain values in the physics object
        Solver phys;
        phys.eos.gamma = 1.4;
        std::get<0>(phys.terms).alpha_switch = spmhd::switches::CullenDehnen{0.0, args.real("alpha-max", 0, 10), 0.1};
        std::get<1>(phys.terms).alpha_u = 1.0;
        // Step 4, a set-up and the run: setup::shock_tube returns a ready spmhd::System<Solver>
        auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::sod(int(args.integer("nx", 8, 100000))));
        const double norm = kernel_integral();
        if (std::abs(norm - 1) > 1e-4) throw std::logic_error("own_solver: the kernel integrates to " + std::to_string(norm));
        cli::evolve_and_write(sys, args.real("tend", 0, 1e3), cli::prepare_output(args.str("out")));
    });
}
