// SPDX-License-Identifier: MIT
// Module header: neighbour finding (cell grid, CSR lists in gather/scatter/symmetric form, brute force).
#pragma once

#include "spmhd/neighbours/cell_grid.hpp"
#include "spmhd/neighbours/neighbour_list.hpp"
#include "spmhd/neighbours/tree.hpp"
