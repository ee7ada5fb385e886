// SPDX-License-Identifier: MIT
// ohmic_diffusion: decay of a sinusoidal field by Ohmic resistivity, B_y = 0.1 sin(2 pi x) -> exp(-eta k^2 t);
// --sts on integrates the resistivity by RKL2 super-timestepping (spmhd::SuperTimestepLeapfrog).
#include "common/cli.hpp"
#include "common/run.hpp"

#include <spmhd/spmhd.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <type_traits>

namespace {

/// Amplitude of the sin(2 pi x) mode of B_y: 2 <B_y sin(2 pi x)> over the (uniform, equal-mass) particles.
template <class Sys>
double amplitude(const Sys& sys) {
    const auto& ps = sys.particles();
    double s = 0;
    for (spmhd::index_t a = 0; a < ps.size(); ++a) s += ps.B(a, 1) * std::sin(2 * std::numbers::pi * ps.x(a, 0));
    return 2 * s / double(ps.size());
}

/// The Physics: Ohmic resistivity, super-timestepped or not.
template <int Dim, bool Sts>
struct OhmicPhysics {
    using type = spmhd::MHD<Dim, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas, spmhd::nonideal::Ohmic<>>;
};
template <int Dim>
struct OhmicPhysics<Dim, true> {
    using type = spmhd::MHD<Dim, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas, spmhd::nonideal::Ohmic<>,
                            spmhd::nonideal::SuperTimestepping>;
};

template <int Dim, bool Sts>
void run(const cli::Parser& args) {
    using Physics = typename OhmicPhysics<Dim, Sts>::type;
    Physics phys;
    phys.eos.gamma = 5.0 / 3.0;
    const double eta = args.real("eta", 0, 1e3);
    std::get<0>(phys.terms).coefficient.eta = eta;
    const int nx = static_cast<int>(args.integer("nx", 8, 100000));
    typename spmhd::System<Physics>::particles_type ps;
    std::array<spmhd::index_t, Dim> n{};
    n.fill(nx);
    const double dx = 1.0 / nx;
    spmhd::setup::add_lattice(ps, spmhd::Vec<Dim>::Zero(), n, spmhd::Vec<Dim>::Constant(dx), std::pow(dx, Dim), 1.0,
                              phys.eos.energy(1.0, 1.0), phys.hfact);
    for (spmhd::index_t a = 0; a < ps.size(); ++a) ps.B(a, 1) = 0.1 * std::sin(2 * std::numbers::pi * ps.x(a, 0));
    spmhd::System<Physics> sys(phys, spmhd::Box<Dim>::fully_periodic(spmhd::Vec<Dim>::Zero(), spmhd::Vec<Dim>::Ones()), ps);
    const std::string dir = cli::prepare_output(args.str("out"));
    std::ofstream decay(dir + "/decay.csv");
    decay << "t,amplitude,amplitude_exact\n";
    decay.precision(10);
    const double k2 = 4 * std::numbers::pi * std::numbers::pi, a0 = amplitude(sys);
    auto write = [&](const auto& s) { decay << s.time() << ',' << amplitude(s) << ',' << a0 * std::exp(-eta * k2 * s.time()) << '\n'; };
    write(sys);
    std::conditional_t<Sts, spmhd::SuperTimestepLeapfrog, spmhd::Leapfrog> stepper;
    cli::evolve_and_write_with(stepper, sys, args.real("tend", 0, 1e4), dir, write);
    if constexpr (Sts)
        cli::print_super_timestepping(stepper);
    else
        std::printf("explicit leapfrog: %ld force evaluations\n", stepper.force_evaluations());
    const double rate = sys.time() > 0 ? -std::log(amplitude(sys) / a0) / sys.time() : 0.0;
    std::printf("decay rate: measured %.6g, exact eta k^2 = %.6g (relative error %.3e)\n", rate, eta * k2,
                eta > 0 ? std::abs(rate - eta * k2) / (eta * k2) : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
    cli::Parser args("ohmic_diffusion",
                     "Ohmic diffusion: periodic unit box, rho = 1, P = 1, gamma 5/3, B = (0, 0.1 sin 2 pi x, 0); the\n"
                     "amplitude decays as exp(-eta k^2 t), k = 2 pi. Writes DIR/decay.csv (t, amplitude, exact).");
    args.option("dim", "1", "spatial dimension", {"1", "2", "3"})
        .option("nx", "64", "particles per unit length")
        .option("tend", "1", "end time")
        .option("eta", "0.01", "Ohmic resistivity eta_O")
        .option("sts", "off", "super-timestepping (RKL2) of the resistivity", {"on", "off"})
        .option("out", "out/ohmic_diffusion", "output directory (created if missing)");
    return cli::run_main(args, [&] {
        if (!args.parse(argc, argv)) return;
        const bool sts = args.str("sts") == "on";
        cli::dispatch_dim(static_cast<int>(args.integer("dim", 1, 3)), [&]<int D>() {
            if (sts) run<D, true>(args);
            else run<D, false>(args);
        });
    });
}
