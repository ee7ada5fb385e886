// SPDX-License-Identifier: MIT
// shock_tube: Riemann problems along x in 1D, 2D or 3D: Sod (hydro), Brio-Wu and Ryu-Jones 2A (MHD).
#include "common/cli.hpp"
#include "common/run.hpp"
#include "shock_tube_options.hpp"

#include <spmhd/spmhd.hpp>

#include <type_traits>

namespace {

template <class Physics>
void evolve(const cli::Parser& args, Physics phys, const spmhd::setup::ShockTubeParams& params, double t_end_default) {
    auto sys = spmhd::setup::shock_tube(std::move(phys), params);
    const std::string dir = cli::prepare_output(args.str("out"));
    cli::evolve_and_write(sys, args.given("tend") ? args.real("tend", 0, 1e3) : t_end_default, dir);
}

template <int Dim, class Switch>
void run(const cli::Parser& args, const Switch& sw) {
    const std::string problem = args.str("problem");
    const int nx = static_cast<int>(args.integer("nx", 8, 100000));
    auto configure = [&](auto& phys) {
        std::get<0>(phys.terms).alpha_switch = sw;
        std::get<0>(phys.terms).beta = args.real("beta", 0, 10);
        std::get<1>(phys.terms).alpha_u = args.real("alpha-u", 0, 10);
    };
    if (problem == "sod") {
        using Physics = spmhd::Hydro<Dim, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                                     spmhd::dissipation::Viscosity<Switch>, spmhd::dissipation::Conductivity>;
        Physics phys;
        phys.eos.gamma = 1.4;
        configure(phys);
        evolve(args, phys, spmhd::setup::sod(nx), 0.2);
    } else if constexpr (std::is_same_v<Switch, spmhd::switches::Constant>) {
        cli::dispatch_divb<false>(args.str("divb"), [&]<class DivB>() {
            using Physics = spmhd::MHD<Dim, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                                       spmhd::dissipation::Viscosity<Switch>, spmhd::dissipation::Conductivity,
                                       spmhd::dissipation::Resistivity<>, DivB>;
            Physics phys;
            configure(phys);
            std::get<2>(phys.terms).alpha_switch.alpha_B = args.real("alpha-b", 0, 10);
            if (problem == "brio-wu") {
                phys.eos.gamma = 2.0;
                evolve(args, phys, spmhd::setup::brio_wu(nx), 0.1);
            } else {
                phys.eos.gamma = 5.0 / 3.0;
                evolve(args, phys, spmhd::setup::ryu_jones_2a(nx), 0.2);
            }
        });
    } else {
        throw cli::UsageError("--av: the MHD shock tubes use a constant alpha (--av constant)");
    }
}

template <int Dim>
void run_switch(const cli::Parser& args) {
    const std::string av = args.str("av");
    const double alpha = args.real("alpha", 0, 10);
    if (av == "constant") run<Dim>(args, spmhd::switches::Constant{alpha});
    else if (av == "morris-monaghan") run<Dim>(args, spmhd::switches::MorrisMonaghan{0.1, alpha, 0.1});
    else run<Dim>(args, spmhd::switches::CullenDehnen{0.0, alpha, 0.1});
}

}  // namespace

int main(int argc, char** argv) {
    cli::Parser args("shock_tube",
                     "Shock tubes on x in [-0.5, 0.5] with equal-mass particles and fixed (inflow) boundary particles\n"
                     "beyond the ends; in 2D/3D a thin periodic slab across the tube.\n"
                     "  sod      left (rho,v,P) = (1,0,1), right (0.125,0,0.1), gamma 1.4, t_end 0.2\n"
                     "  brio-wu  Ryu & Jones 5A: (rho,P,By) = (1,1,1) | (0.125,0.1,-1), Bx = 0.75, gamma 2, t_end 0.1\n"
                     "  rj2a     Ryu & Jones 2A, seven discontinuities, gamma 5/3, t_end 0.2\n"
                     "Units: magnetic pressure B^2/2 (mu_0 = 1).");
    cli::declare_shock_tube_options(args);
    return cli::run_main(args, [&] {
        if (!args.parse(argc, argv)) return;
        cli::dispatch_dim(static_cast<int>(args.integer("dim", 1, 3)), [&]<int D>() { run_switch<D>(args); });
    });
}
