// SPDX-License-Identifier: MIT
// Module header: initial conditions (lattices, shock tubes, Sedov blast).
#pragma once

#include "spmhd/setup/lattice.hpp"
#include "spmhd/setup/sedov.hpp"
#include "spmhd/setup/shock_tube.hpp"
#include "spmhd/setup/orszag_tang.hpp"
#include "spmhd/setup/current_loop.hpp"
#include "spmhd/setup/morton_order.hpp"
