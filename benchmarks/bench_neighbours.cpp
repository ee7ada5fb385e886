// SPDX-License-Identifier: MIT
// bench_neighbours: the neighbour search of a step, in its parts: build the Morton tree (neighbours_build); find
// the gather list r < R h_a cell by cell as the density pass does it, at fixed h (neighbours_query: candidates per
// leaf, then per particle); complete it to the symmetric list (neighbours_symmetric: the extra pairs that System
// keeps beside the gather list, which it reads in place).  Beside them, the plain per-particle query of a uniform
// cell grid (neighbours_grid_query), the baseline.
#include "common/fixture.hpp"

namespace {

using spmhd::index_t;
using bench::HydroPhys;
using bench::Layout;

enum class Part { build, query, symmetric, grid_query };

void BM_neighbours(benchmark::State& state, Part part, Layout layout) {
    auto& f = bench::fixture<HydroPhys>(static_cast<int>(state.range(0)), layout);
    auto& ps = f.sys.particles();
    const auto& box = f.sys.box();
    const HydroPhys& phys = f.sys.physics();
    const double R = HydroPhys::kernel_type::support;
    spmhd::neighbours::Tree<3> tree;
    tree.build(box, ps.x);
    spmhd::neighbours::CellGrid<3> grid;
    grid.build(box, ps.x, spmhd::neighbours::typical_cell_size(ps.h, R));
    spmhd::neighbours::CsrList gather, out;
    spmhd::neighbours::CsrAssembler assembler;
    spmhd::neighbours::ListWorkspace ws;
    // the gather list at the converged h; with tol = infinity each particle stops after one Newton step, so the
    // query times candidate collection and one sum (h restored after each call)
    auto query = [&] {
        spmhd::hydro::compute_density<HydroPhys::kernel_type>(box, ps, tree, phys.hfact, 1e300, phys.max_h_iterations,
                                                              false, &gather, &assembler);
        ps.h = f.h_converged;
    };
    query();
    for (auto _ : state) {
        switch (part) {
        case Part::build: tree.build(box, ps.x); break;
        case Part::query: query(); break;
        case Part::symmetric: spmhd::neighbours::extra_pairs(assembler, box, ps.x, ps.h, R, out, ws); break;
        case Part::grid_query: out = spmhd::neighbours::build_gather(grid, box, ps.x, ps.h, R); break;
        }
        benchmark::DoNotOptimize(out.index.data());
        benchmark::ClobberMemory();
    }
    const double pairs = part == Part::symmetric ? double(gather.pairs() + out.pairs()) : double(gather.pairs());
    bench::set_counters(state, double(ps.size()), pairs, part == Part::build ? 0 : 8);
}

}  // namespace

BENCHMARK_CAPTURE(BM_neighbours, build, Part::build, Layout::uniform)->Name("neighbours_build")->Apply(bench::sizes);
BENCHMARK_CAPTURE(BM_neighbours, query, Part::query, Layout::uniform)->Name("neighbours_query")->Apply(bench::sizes);
BENCHMARK_CAPTURE(BM_neighbours, symmetric, Part::symmetric, Layout::uniform)
    ->Name("neighbours_symmetric")->Apply(bench::sizes);
BENCHMARK_CAPTURE(BM_neighbours, grid_query, Part::grid_query, Layout::uniform)
    ->Name("neighbours_grid_query")->Apply(bench::sizes);
BENCHMARK_CAPTURE(BM_neighbours, query_clustered, Part::query, Layout::clustered)
    ->Name("neighbours_query_clustered")->Apply(bench::sizes);

BENCHMARK_MAIN();
