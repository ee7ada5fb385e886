// SPDX-License-Identifier: MIT
// The shock_tube driver's own options (besides the run control every driver has), declared once for the driver and
// for the fuzz harness of the parameter file (tests/fuzz/fuzz_config_file.cpp), which parses files against them.
#pragma once

#include "common/cli.hpp"

namespace cli {

inline Parser& declare_shock_tube_options(Parser& args) {
    args.option("problem", "sod", "the Riemann problem", {"sod", "brio-wu", "rj2a"})
        .option("dim", "1", "spatial dimension", {"1", "2", "3"})
        .option("nx", "400", "particles per unit length on the dense side (spacing 1/nx)")
        .option("tend", "", "end time (default: the problem's)")
        .option("out", "out/shock_tube", "output directory (created if missing)")
        .option("av", "constant", "artificial-viscosity switch", {"constant", "morris-monaghan", "cullen-dehnen"})
        .option("alpha", "1", "alpha (constant) or alpha_max (switches)")
        .option("beta", "2", "beta of the viscous signal speed")
        .option("alpha-u", "1", "artificial conductivity parameter")
        .option("alpha-b", "1", "artificial resistivity parameter (MHD problems)")
        .option("divb", "constrained-varspeed", "div B control scheme (MHD problems)",
                {"none", "powell", "dedner", "constrained", "constrained-varspeed"});
    return args;
}

}  // namespace cli
