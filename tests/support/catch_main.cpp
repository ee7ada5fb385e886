// SPDX-License-Identifier: MIT
// Catch2's main(), compiled once into the spmhd_catch_main object library that every test executable links.
// Floating-point exceptions (invalid, divide-by-zero, overflow) trap in every test unless SPMHD_FPE_TRAP=0
// (support/fpe.hpp).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "support/fpe.hpp"

int main(int argc, char* argv[]) {
    spmhd::test::enable_fpe_traps_from_env();
    return Catch::Session().run(argc, argv);
}
