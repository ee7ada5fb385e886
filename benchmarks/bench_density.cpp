// SPDX-License-Identifier: MIT
// bench_density: the h-rho iteration with grad-h terms and the velocity-gradient estimates (hydro::compute_density),
// beside a hand-written raw loop: one fixed-h density sum over the gather list.
#include "common/fixture.hpp"

namespace {

using spmhd::index_t;

using bench::HydroPhys;
using bench::Layout;
using K = HydroPhys::kernel_type;

/// One density evaluation of fixed work: every call starts from the converged h (restored untimed), so it is a
/// Newton iteration per particle plus the final pass (h_iterations reports the mean count per particle).
void BM_density(benchmark::State& state, Layout layout) {
    auto& f = bench::fixture<HydroPhys>(static_cast<int>(state.range(0)), layout);
    auto& ps = f.sys.particles();
    const HydroPhys& phys = f.sys.physics();
    spmhd::neighbours::Tree<3> tree;  // as System::compute_density builds it
    tree.build(f.sys.box(), ps.x);
    spmhd::hydro::DensityStats stats;
    for (auto _ : state) {
        state.PauseTiming();
        ps.h = f.h_converged;
        state.ResumeTiming();
        stats = spmhd::hydro::compute_density<K>(f.sys.box(), ps, tree, phys.hfact, phys.h_tolerance,
                                                 phys.max_h_iterations);
        benchmark::DoNotOptimize(stats);
        benchmark::DoNotOptimize(ps.rho.data());
        benchmark::ClobberMemory();
    }
    const double n = double(ps.size());
    bench::set_counters(state, n, double(stats.neighbour_sum), bench::flops_density_pair);
    state.counters["h_iterations"] = benchmark::Counter(double(stats.total_iterations) / n);
}

/// Baseline: rho_a = sum_b m_b W(r_ab, h_a) at fixed h over the CSR gather list, the minimal density loop.
void BM_density_raw(benchmark::State& state) {
    auto& f = bench::fixture<HydroPhys>(static_cast<int>(state.range(0)), Layout::uniform);
    auto& ps = f.sys.particles();
    spmhd::neighbours::Tree<3> tree;
    tree.build(f.sys.box(), ps.x);
    spmhd::neighbours::CsrList gather;
    spmhd::hydro::compute_density<K>(f.sys.box(), ps, tree, f.sys.physics().hfact, f.sys.physics().h_tolerance,
                                     f.sys.physics().max_h_iterations, false, &gather);
    const auto& box = f.sys.box();
    const index_t n = ps.size();
    Eigen::ArrayXd rho(n);
    const double* x = ps.x.data();
    const double* m = ps.m.data();
    const double* h = ps.h.data();
    for (auto _ : state) {
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            const double hinv = 1 / h[a];
            double s = m[a] * K::f<3>(0.0);
            const auto* nb = gather.begin(a);
            const std::size_t c = gather.count(a);
            SPMHD_SIMD(reduction(+ : s))
            for (std::size_t j = 0; j < c; ++j) {
                const index_t b = nb[j];
                double r2 = 0;
                for (int k = 0; k < 3; ++k) {
                    double d = x[a + k * n] - x[b + k * n];
                    d = d > 0.5 ? d - 1 : (d < -0.5 ? d + 1 : d);
                    r2 += d * d;
                }
                s += m[b] * K::f<3>(std::sqrt(r2) * hinv);
            }
            rho[a] = s * K::sigma<3> * hinv * hinv * hinv;
        }
        benchmark::DoNotOptimize(rho.data());
        benchmark::ClobberMemory();
    }
    (void)box;
    bench::set_counters(state, double(n), double(gather.pairs()), 20);
}

}  // namespace

BENCHMARK_CAPTURE(BM_density, uniform, Layout::uniform)->Name("density")->Apply(bench::sizes);
BENCHMARK_CAPTURE(BM_density, clustered, Layout::clustered)->Name("density_clustered")->Apply(bench::sizes);
BENCHMARK(BM_density_raw)->Name("density_raw")->Apply(bench::sizes);

BENCHMARK_MAIN();
