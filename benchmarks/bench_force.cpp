// SPDX-License-Identifier: MIT
// bench_force: the force loop (hydro::compute_forces) of the hydro and of the full MHD solver over a list built
// once, beside a hand-written raw loop: the SPH pressure force alone over the same symmetric list.
#include "common/fixture.hpp"

namespace {

using spmhd::index_t;

using bench::HydroPhys;
using bench::Layout;
using bench::MhdPhys;

template <class Phys>
void BM_force(benchmark::State& state, double flops) {
    auto& f = bench::fixture<Phys>(static_cast<int>(state.range(0)), Layout::uniform);
    auto& ps = f.sys.particles();
    spmhd::hydro::ForceStats stats;
    for (auto _ : state) {
        stats = spmhd::hydro::compute_forces(f.sys.physics(), f.sys.box(), ps, f.sys.neighbour_list());
        benchmark::DoNotOptimize(stats);
        benchmark::DoNotOptimize(ps.a.data());
        benchmark::ClobberMemory();
    }
    bench::set_counters(state, double(ps.size()), double(stats.pairs), flops);
}

/// Baseline: dv_a/dt = -sum_b m_b [P_a/(Omega_a rho_a^2) F_a + P_b/(Omega_b rho_b^2) F_b] rhat, nothing else.
void BM_force_raw(benchmark::State& state) {
    auto& f = bench::fixture<HydroPhys>(static_cast<int>(state.range(0)), Layout::uniform);
    auto& ps = f.sys.particles();
    using K = HydroPhys::kernel_type;
    const spmhd::neighbours::CsrList list = f.sys.neighbour_list().flatten();
    const index_t n = ps.size();
    Eigen::ArrayXd pterm = ps.P / (ps.omega * ps.rho * ps.rho);
    Eigen::Array<double, Eigen::Dynamic, 3> acc(n, 3);
    const double* x = ps.x.data();
    const double* m = ps.m.data();
    const double* h = ps.h.data();
    const double* pt = pterm.data();
    for (auto _ : state) {
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            double ax = 0, ay = 0, az = 0;
            const double ha = h[a];
            const auto* nb = list.begin(a);
            const std::size_t c = list.count(a);
            SPMHD_SIMD(reduction(+ : ax, ay, az))
            for (std::size_t j = 0; j < c; ++j) {
                const index_t b = nb[j];
                double d[3], r2 = 0;
                for (int k = 0; k < 3; ++k) {
                    double dk = x[a + k * n] - x[b + k * n];
                    d[k] = dk > 0.5 ? dk - 1 : (dk < -0.5 ? dk + 1 : dk);
                    r2 += d[k] * d[k];
                }
                const double r = std::sqrt(r2), rinv = r > 0 ? 1 / r : 0;
                const double fa = K::sigma<3> / (ha * ha * ha * ha) * K::df<3>(r / ha);
                const double fb = K::sigma<3> / (h[b] * h[b] * h[b] * h[b]) * K::df<3>(r / h[b]);
                const double s = m[b] * (pt[a] * fa + pt[b] * fb) * rinv;
                ax -= s * d[0];
                ay -= s * d[1];
                az -= s * d[2];
            }
            acc(a, 0) = ax;
            acc(a, 1) = ay;
            acc(a, 2) = az;
        }
        benchmark::DoNotOptimize(acc.data());
        benchmark::ClobberMemory();
    }
    bench::set_counters(state, double(n), double(list.pairs()), 40);
}

void BM_force_hydro(benchmark::State& state) { BM_force<HydroPhys>(state, bench::flops_hydro_pair); }
void BM_force_mhd(benchmark::State& state) { BM_force<MhdPhys>(state, bench::flops_mhd_pair); }

}  // namespace

BENCHMARK(BM_force_hydro)->Name("force_hydro")->Apply(bench::sizes);
BENCHMARK(BM_force_mhd)->Name("force_mhd")->Apply(bench::sizes);
BENCHMARK(BM_force_raw)->Name("force_raw")->Apply(bench::sizes);

BENCHMARK_MAIN();
