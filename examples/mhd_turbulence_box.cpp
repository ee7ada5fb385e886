// SPDX-License-Identifier: MIT
// mhd_turbulence_box: a 3D periodic magnetised box driven by nothing but its initial ABC flow and field, to time
// the default SPMHD solver side by side with other codes: prints ns/particle/step, neighbours per particle and the
// time split by phase (neighbours, density, force, update).
#include "common/cli.hpp"
#include "common/run.hpp"

#include <spmhd/spmhd.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace {

/// The default 3D SPMHD solver (as bench_step): cubic spline, hfact 1.2, Cullen & Dehnen viscosity, conductivity,
/// Tricco & Price resistivity switch, constrained cleaning with variable speed.
using Physics = spmhd::MHD<3, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                           spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                           spmhd::dissipation::Conductivity,
                           spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                           spmhd::divb::ConstrainedVariableSpeed>;

/// The Arnold-Beltrami-Childress pattern (A = B = C = 1) at x: a Beltrami field, curl F = 2 pi F.
spmhd::Vec<3> abc(const spmhd::Vec<3>& x) {
    const double k = 2 * std::numbers::pi;
    return {std::sin(k * x[2]) + std::cos(k * x[1]), std::sin(k * x[0]) + std::cos(k * x[2]),
            std::sin(k * x[1]) + std::cos(k * x[0])};
}

void run(const cli::Parser& args) {
    Physics phys;
    phys.eos.gamma = 5.0 / 3.0;
    const int nx = static_cast<int>(args.integer("nx", 8, 100000));
    const double mach = args.real("mach", 0, 10), beta = args.real("beta", 1e-3, 1e6);
    const double jitter = args.real("jitter", 0, 0.4);
    // rho = 1, P = 1: c_s = sqrt(gamma); v = mach c_s ABC/sqrt(3) (rms speed mach c_s); B = B0 (e_x + ABC/sqrt(3))
    // with B0 from beta = 2 P / B0^2
    const double cs = std::sqrt(phys.eos.gamma), B0 = std::sqrt(2.0 / beta);
    typename spmhd::System<Physics>::particles_type ps;
    const double dx = 1.0 / nx;
    std::array<spmhd::index_t, 3> n{};
    n.fill(nx);
    spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Zero(), n, spmhd::Vec<3>::Constant(dx), dx * dx * dx, 1.0,
                              phys.eos.energy(1.0, 1.0), phys.hfact);
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    std::mt19937_64 rng(12345u);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {
        for (int k = 0; k < 3; ++k) ps.x(a, k) = box.wrap(k, ps.x(a, k) + jitter * dx * uni(rng));
        const spmhd::Vec<3> f = abc(ps.pos(a)) / std::sqrt(3.0);
        for (int k = 0; k < 3; ++k) {
            ps.v(a, k) = mach * cs * f[k];
            ps.B(a, k) = B0 * ((k == 0 ? 1.0 : 0.0) + f[k]);
        }
    }
    if (args.str("order") == "morton") spmhd::setup::sort_along_morton_curve(ps, box);  // neighbours close in memory
    spmhd::System<Physics> sys(phys, box, std::move(ps));
    sys.set_reorder_interval(static_cast<int>(args.integer("reorder", 0, 1000000)));  // (final.csv: set-up order)
    const std::string dir = cli::prepare_output(args.str("out"));
    sys.reset_phase_times();
    const auto wall0 = std::chrono::steady_clock::now();
    cli::evolve_and_write(sys, args.real("tend", 0, 1e4), dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double steps = double(std::max(sys.steps(), 1L)), N = double(sys.particles().size());
    const auto& t = sys.phase_times();
    const double per = 1e9 / (steps * N);
    std::printf("timing: %.0f ns/particle/step over %ld steps of %lld particles (%.1f neighbours/particle, %.2f h "
                "iterations/particle; wall clock, OMP threads as set by OMP_NUM_THREADS)\n",
                wall * per, sys.steps(), static_cast<long long>(sys.particles().size()),
                double(sys.force_stats().pairs) / N, double(sys.density_stats().total_iterations) / N);
    std::printf("phases (ns/particle/step): neighbours %.0f, density %.0f, force %.0f, update %.0f; I/O and "
                "diagnostics %.0f\n",
                t.neighbours * per, t.density * per, t.force * per, t.update * per, wall * per - t.total() * per);
}

}  // namespace

int main(int argc, char** argv) {
    cli::Parser args("mhd_turbulence_box",
                     "A 3D periodic magnetised box (rho = 1, P = 1, gamma 5/3) with an ABC velocity field of rms Mach\n"
                     "number --mach and a field B0 (e_x + ABC/sqrt 3), beta = 2P/B0^2, evolved with the default SPMHD\n"
                     "solver. Prints ns/particle/step and the split by phase, for timing against other codes.");
    args.option("nx", "32", "particles per unit length (nx^3 in all)")
        .option("tend", "0.05", "end time")
        .option("mach", "0.5", "rms Mach number of the initial flow")
        .option("beta", "10", "plasma beta 2P/B0^2 of the uniform field component")
        .option("jitter", "0.05", "random displacement of the lattice, in units of the spacing")
        .option("order", "morton", "memory order of the particles: along the tree's Morton curve, or lattice order",
                {"morton", "lattice"})
        .option("reorder", "5", "steps between reorderings of the particles along the Morton curve as the flow moves "
                "them (0: never)")
        .option("out", "out/mhd_turbulence_box", "output directory (created if missing)");
    return cli::run_main(args, [&] {
        if (!args.parse(argc, argv)) return;
        run(args);
    });
}
