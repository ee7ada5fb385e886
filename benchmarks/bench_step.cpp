// SPDX-License-Identifier: MIT
// bench_step: one whole kick-drift-kick leapfrog step of the largest stable size (grid, density, list, EOS,
// forces, time step, switch updates, state check) of the default 3D SPMHD solver (bench::MhdPhys) and of the
// hydro solver, uniform and at 1000:1 clustering.  The system evolves across iterations, after relax_steps.
// Also reports the time split by phase (System::phase_times) and the resident memory per particle of the fixture
// (system, lists, grid, stepper buffers: RSS growth from before the fixture was built, /proc/self/statm).
#include "common/fixture.hpp"

namespace {

using spmhd::index_t;

using bench::HydroPhys;
using bench::Layout;
using bench::MhdPhys;

/// The steps are timed once the flow has disordered the lattice the particles start on, so that they measure what a
/// long run's steps cost: relax_steps untimed steps first, once per fixture, a whole number of reordering periods.
/// (At 64^3 the step costs some 20% more from step 15-20 on than in the first ten: more neighbours, irregular tree
/// leaves, wider groups.  A step moves the particles the same fraction of their spacing at any resolution, dt being
/// proportional to h.)
inline constexpr long relax_steps = 20;
static_assert(relax_steps % bench::reorder_interval == 0);

template <class Phys>
void BM_step(benchmark::State& state, Layout layout, double flops) {
    auto& f = bench::fixture<Phys>(static_cast<int>(state.range(0)), layout);
    while (f.sys.steps() < relax_steps) f.stepper.step(f.sys);
    f.sys.reset_phase_times();
    const bool peak_known = bench::reset_peak_resident();  // the peak over the timed steps, not the set-up's
    // An iteration is one period of the reordering (reorder_interval steps, the last of which reorders), so that
    // every timing holds the reordering's share, whatever the number of iterations: with an iteration of one step,
    // the 1-3 iterations of 64^3 and 100^3 (steps 21-23) held no reordering, those of 32^3 some.
    long steps = 0;
    for (auto _ : state) {
        for (int s = 0; s < bench::reorder_interval; ++s) f.stepper.step(f.sys);
        steps += bench::reorder_interval;
        benchmark::DoNotOptimize(f.sys.particles().x.data());
        benchmark::ClobberMemory();
    }
    const double n = double(f.sys.particles().size());
    const double pairs = double(f.sys.force_stats().pairs);
    // (per iteration: reorder_interval steps' particles and pairs; the flop count is per pair)
    bench::set_counters(state, n * bench::reorder_interval, pairs * bench::reorder_interval,
                        flops + bench::flops_density_pair * double(f.sys.density_stats().neighbour_sum) / pairs);
    state.counters["h_iterations"] = benchmark::Counter(double(f.sys.density_stats().total_iterations) / n);
    const auto& t = f.sys.phase_times();
    const double per = 1e9 / (double(steps) * n);  // ns per particle per step
    state.counters["ns_neighbours"] = benchmark::Counter(t.neighbours * per);
    state.counters["ns_density"] = benchmark::Counter(t.density * per);
    state.counters["ns_force"] = benchmark::Counter(t.force * per);
    state.counters["ns_update"] = benchmark::Counter(t.update * per);
    // peak resident memory during the steps, less what was resident before the system was built (where the peak
    // cannot be reset: resident memory after the steps) and less the fixture's own copy of h (not the solver's)
    const double fixture_own = double(f.h_converged.size()) * double(sizeof(double));
    const double used = (peak_known ? bench::peak_resident_bytes() : bench::resident_bytes()) - f.rss_before - fixture_own;
    state.counters["bytes_per_particle"] = benchmark::Counter(used / n);
}

void BM_step_mhd(benchmark::State& state) { BM_step<MhdPhys>(state, Layout::uniform, bench::flops_mhd_pair); }
void BM_step_mhd_clustered(benchmark::State& state) {
    BM_step<MhdPhys>(state, Layout::clustered, bench::flops_mhd_pair);
}
void BM_step_hydro(benchmark::State& state) { BM_step<HydroPhys>(state, Layout::uniform, bench::flops_hydro_pair); }

}  // namespace

BENCHMARK(BM_step_mhd)->Name("step")->Apply(bench::sizes);
BENCHMARK(BM_step_mhd_clustered)->Name("step_clustered")->Apply(bench::sizes);
BENCHMARK(BM_step_hydro)->Name("step_hydro")->Apply(bench::sizes);

BENCHMARK_MAIN();
