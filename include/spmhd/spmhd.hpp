// SPDX-License-Identifier: MIT
// Umbrella header: every physics module of spmhd (io/ is opt-in: include spmhd/io/csv.hpp yourself).
#pragma once

#include "spmhd/version.hpp"
#include "spmhd/core/box.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/particles.hpp"
#include "spmhd/core/types.hpp"
#include "spmhd/kernel.hpp"
#include "spmhd/eos.hpp"
#include "spmhd/neighbours.hpp"
#include "spmhd/dissipation.hpp"
#include "spmhd/hydro.hpp"
#include "spmhd/time.hpp"
#include "spmhd/nonideal.hpp"
#include "spmhd/setup.hpp"
#include "spmhd/diagnostics/conservation.hpp"
#include "spmhd/diagnostics/divb.hpp"
#include "spmhd/diagnostics/guards.hpp"
