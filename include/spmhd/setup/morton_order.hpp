// SPDX-License-Identifier: MIT
// Set-up: store the particles along the Morton curve, so that particles close in space are close in memory.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/particles.hpp"
#include "spmhd/neighbours/tree.hpp"

namespace spmhd::setup {

/// Reorders the particles (every field) along the Morton curve of neighbours::Tree, the order in which the density
/// pass and the force loop visit them: a particle's neighbours then lie in a few contiguous runs of memory, so the
/// pair loops gather them from fewer cache lines (bench_step MHD 64^3: about 15% faster than lattice order).  Call
/// before constructing the System; particle indices change (the i-th particle of the set-up is no longer index i).
/// The order decays as particles move: a run does not re-sort (that would need particle ids through the I/O).
template <int Dim, int VDim, class Real>
void sort_along_morton_curve(ParticleData<Dim, VDim, Real>& ps, const Box<Dim, Real>& box) {
    neighbours::Tree<Dim, Real> tree;
    tree.build(box, ps.x);
    ps.permute(tree.order());
}

}  // namespace spmhd::setup
