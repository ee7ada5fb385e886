// SPDX-License-Identifier: MIT
// c_shock: the standing, oblique, isothermal C-shock of ambipolar diffusion (Mac Low et al. 1995; Wurster,
// Price & Ayliffe 2014, section 4.3) in its own frame, started from the semi-analytic profile and held
// between an inflow and an outflow piston; the particle profile is compared with the exact one at the end.
// --sts on integrates the ambipolar diffusion by RKL2 super-timestepping (spmhd::SuperTimestepLeapfrog): its explicit
// step shrinks as h^2, so a fully explicit run costs ~nx^3.
#include "common/cli.hpp"
#include "common/run.hpp"

#include <spmhd/io/csv.hpp>
#include <spmhd/setup/c_shock.hpp>
#include <spmhd/spmhd.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <type_traits>

namespace {

template <class Physics>
void run(Physics phys, const cli::Parser& args) {
    spmhd::setup::CShock shock;
    shock.exponent = args.real("ion-exponent", 0, 1);
    auto& coef =
        std::get<spmhd::nonideal::Ambipolar<spmhd::nonideal::AmbipolarIonDensity>>(phys.terms).coefficient;
    coef.gamma_AD = shock.gamma_AD;
    coef.C = shock.C;
    coef.exponent = shock.exponent;
    const spmhd::setup::CShockProfile prof(shock);
    const double t_end = args.real("tend", 0, 100);
    const double upstream = std::max(-prof.x_start(), 0.0) + 2.0 + shock.v0 * t_end;  // precursor + inflow
    const double downstream = prof.x_end() + 4.0 + shock.vx(prof.By_downstream()) * t_end;
    auto sys = spmhd::setup::c_shock(phys, prof, static_cast<int>(args.integer("nx", 2, 10000)), upstream,
                                     downstream);
    const std::string dir = cli::prepare_output(args.str("out"));
    std::printf(
        "C-shock: M_A = %g, theta = %g deg, c_s = %g, rho_i = %g rho^%g, gamma_AD = %g: rho 1 -> %.4f, "
        "By %.4f -> %.4f, vx %g -> %.4f; width (10%%-90%% of By) %.3f\n",
        shock.v0 * std::sqrt(shock.rho0) / shock.B0, shock.theta * 180 / std::numbers::pi, shock.cs, shock.C,
        shock.exponent, shock.gamma_AD, shock.rho(prof.By_downstream()), shock.By0(), prof.By_downstream(),
        shock.v0, shock.vx(prof.By_downstream()),
        prof.x_at(shock.By0() + 0.9 * (prof.By_downstream() - shock.By0())) -
            prof.x_at(shock.By0() + 0.1 * (prof.By_downstream() - shock.By0())));
    // (the super-timestepped Physics, with nonideal::SuperTimestepping, takes the RKL2 leapfrog)
    std::conditional_t<Physics::super_timestepping, spmhd::SuperTimestepLeapfrog, spmhd::Leapfrog> stepper;
    cli::evolve_and_write_with(stepper, sys, t_end, dir);
    if constexpr (Physics::super_timestepping) cli::print_super_timestepping(stepper);

    // compare with the steady profile at the particles' positions (the shock frame: no shift expected)
    const auto& ps = sys.particles();
    std::vector<double> rho_x, vx_x, By_x;
    double dr = 0, dv = 0, db = 0, mr = 0;
    int count = 0;
    const double lo = prof.x_start() - 1, hi = prof.x_end() + 1;
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {  // write_particles indexes the columns by particle
        const double x = ps.x(a, 0);
        rho_x.push_back(prof.rho(x));
        vx_x.push_back(prof.vx(x));
        By_x.push_back(prof.By(x));
        if (ps.is_fixed(a) || x < lo || x > hi)
            continue;
        const double er = std::abs(ps.rho[a] - rho_x.back()) / rho_x.back();
        dr += er;
        mr = std::max(mr, er);
        dv += std::abs(ps.v(a, 0) - vx_x.back()) / vx_x.back();
        db += std::abs(ps.B(a, 1) - By_x.back()) / By_x.back();
        ++count;
    }
    spmhd::io::write_particles(dir + "/final.csv", sys,
                               {{"rho_exact", rho_x}, {"vx_exact", vx_x}, {"By_exact", By_x}});
    // where the particles' By crosses the midpoint (first crossing from upstream)
    const double half = 0.5 * (shock.By0() + prof.By_downstream());
    double x_mid = std::numeric_limits<double>::quiet_NaN(), xp = 0, bp = 0;
    bool have = false;
    for (spmhd::index_t a = 0; a < ps.size(); ++a) {  // particles keep their order in 1D
        if (ps.is_fixed(a))
            continue;
        const double x = ps.x(a, 0), b = ps.B(a, 1);
        if (have && bp < half && b >= half) {
            x_mid = xp + (half - bp) / (b - bp) * (x - xp);
            break;
        }
        xp = x;
        bp = b;
        have = true;
    }
    if (count > 0)
        std::printf(
            "deviation from the exact profile over [%.2f, %.2f] (%d particles): mean |drho|/rho = %.3e "
            "(max %.3e), mean |dvx|/vx = %.3e, mean |dBy|/By = %.3e; By midpoint at x = %.4f (exact 0)\n",
            lo, hi, count, dr / count, mr, dv / count, db / count, x_mid);
}

}  // namespace

int main(int argc, char** argv) {
    cli::Parser args(
        "c_shock",
        "Standing isothermal C-shock (Mac Low et al. 1995; Wurster, Price & Ayliffe 2014): in the shock\n"
        "frame gas enters at v0 = 5 with rho = 1, |B| = 1 at 45 degrees to the normal (M_A = 5), c_s = 0.1,\n"
        "ambipolar diffusion eta_A = B^2/(gamma_AD rho rho_i), gamma_AD = 1, rho_i = rho^exponent. The\n"
        "particles start on the semi-analytic profile (RK4 integration of the steady equations) between an\n"
        "inflow and an outflow piston of fixed particles; at --tend the profile is compared with the exact\n"
        "one. final.csv has the extra columns rho_exact, vx_exact, By_exact.");
    args.option("nx", "5", "upstream particles per unit length (downstream ~8x denser)")
        .option("tend", "3", "end time (the flow crosses the shock in ~ 5)")
        .option("ion-exponent", "0.5", "rho_i = rho^exponent (0: constant ion density)")
        .option("viscosity", "none", "artificial viscosity", {"none", "cullen-dehnen"})
        .option("sts", "on", "super-timestepping (RKL2) of the ambipolar diffusion (off: explicit)", {"on", "off"})
        .option("out", "out/c_shock", "output directory (created if missing)");
    return cli::run_main(args, [&] {
        if (!args.parse(argc, argv))
            return;
        namespace ni = spmhd::nonideal;
        using K = spmhd::kernel::QuinticSpline;
        using E = spmhd::eos::Isothermal;
        using A = ni::Ambipolar<ni::AmbipolarIonDensity>;
        using AV = spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>;
        using STS = ni::SuperTimestepping;
        const bool viscous = args.str("viscosity") == "cullen-dehnen", sts = args.str("sts") == "on";
        if (sts && viscous)
            run(spmhd::MHD<1, K, E, A, AV, STS>{}, args);
        else if (sts)
            run(spmhd::MHD<1, K, E, A, STS>{}, args);
        else if (viscous)
            run(spmhd::MHD<1, K, E, A, AV>{}, args);
        else
            run(spmhd::MHD<1, K, E, A>{}, args);
    });
}
