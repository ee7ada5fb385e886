// SPDX-License-Identifier: MIT
// What the benchmarks share: the solvers timed, the particle set-ups (uniform and 1000:1 clustered), one cached
// fixture per (set-up, size), and the rate counters.
//
// Counters, set by set_counters(); Google Benchmark divides the "rate" ones by the measured time:
//   t_per_particle, t_per_pair   seconds per particle (per neighbour pair) per call (kIsIterationInvariantRate |
//                                kInvert; the console shows an SI prefix, JSON gives seconds);
//   particles_per_s, pairs_per_s particle updates and pairs per second;
//   gflops                       10^9 floating-point operations per second, from the nominal count per pair below;
//   neighbours                   pairs per particle.
// Times are wall-clock (UseRealTime): the kernels run OpenMP threads, whose CPU time the default timer misses.
// The thread count is OMP_NUM_THREADS.  Only one fixture is alive at a time, so memory stays near that of one.
#pragma once

// GCC 12 with -march=native on AVX-512 machines warns "'__Y' may be used uninitialized" inside avx512fintrin.h's
// _mm512_undefined_pd (the intentional self-initialisation `__m512d __Y = __Y;`) whenever Eigen inlines a vectorised
// min/maxCoeff (GCC bug 105593, fixed in GCC 13): a false positive in a system header, silenced for these includes.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <spmhd/spmhd.hpp>
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic pop
#endif

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <utility>
#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

namespace bench {

using spmhd::index_t;

/// Hydro: cubic spline, ideal gas, Cullen & Dehnen viscosity, conductivity.
using HydroPhys = spmhd::Hydro<3, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                               spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                               spmhd::dissipation::Conductivity>;
/// The default 3D SPMHD solver of the performance goals: cubic spline (hfact 1.2), Cullen & Dehnen viscosity,
/// conductivity, Tricco & Price resistivity switch, constrained hyperbolic/parabolic cleaning (variable speed).
using MhdPhys = spmhd::MHD<3, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                           spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                           spmhd::dissipation::Conductivity,
                           spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                           spmhd::divb::ConstrainedVariableSpeed>;

/// Nominal floating-point operations per pair (sqrt and division counted as one), counted from the source:
///   density: per candidate and Newton iteration 13 (r^2 done once per member: 8), the final pass 40;
///   hydro force loop 95; MHD force loop 230 (the count for the full SPMHD pair, which ours matches).
inline constexpr double flops_density_pair = 60, flops_hydro_pair = 95, flops_mhd_pair = 230;

/// Steps between reorderings of the particles along the Morton curve (System::set_reorder_interval) in the flows that
/// bench_step and scripts/ab-step.sh evolve: every 5 steps gave the shortest steps in scripts/ab-step.sh over 50
/// steps at 64^3 (3: 0.977, 5: 0.956, 10: 0.970, 20: 0.984 of the mean step without reordering), when a reordering
/// cost some 230 ns per particle at 64^3 (a sixth of a step; ~120-160 since its extra pairs are renamed, not searched
/// for again).
inline constexpr int reorder_interval = 5;

enum class Layout { uniform, clustered };

/// N = nx^3 particles of equal mass in the periodic unit box, u = 1, with a magnetised flow:
///   uniform:   a lattice jittered by up to 0.05 dx, rho = 1;
///   clustered: half the particles on a lattice over the whole box, half on a lattice in the cube of side 0.1 at
///              the box centre (1000:1 density contrast, the same mass per particle).
/// v = 0.1 (sin 2 pi y, sin 2 pi z, sin 2 pi x) + jitter of 0.01;  B = (1, 0.5 sin 2 pi x, 0.5 cos 2 pi y) B0 with
/// beta = 2P/B^2 ~ 10 (B is ignored by the hydro solver).  The particles are stored along the Morton curve
/// (setup::sort_along_morton_curve).  The System's constructor computes the first rates.
template <class Phys>
spmhd::System<Phys> make_system(int nx, Layout layout) {
    using Sys = spmhd::System<Phys>;
    Phys phys{};
    typename Sys::particles_type ps;
    const auto box = spmhd::Box<3>::fully_periodic(spmhd::Vec<3>::Zero(), spmhd::Vec<3>::Ones());
    const double n_total = double(nx) * nx * nx;
    const double m = 1.0 / n_total;
    if (layout == Layout::uniform) {
        const double dx = 1.0 / nx;
        std::array<index_t, 3> n{};
        n.fill(nx);
        spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Zero(), n, spmhd::Vec<3>::Constant(dx), m, 1.0, 1.0, phys.hfact);
    } else {
        const int nb = static_cast<int>(std::lround(std::cbrt(0.5 * n_total)));
        std::array<index_t, 3> n{};
        n.fill(nb);
        const double rho_b = double(nb) * nb * nb * m;  // background
        spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Zero(), n, spmhd::Vec<3>::Constant(1.0 / nb), m, rho_b, 1.0,
                                  phys.hfact);
        const double side = 0.1;
        spmhd::setup::add_lattice(ps, spmhd::Vec<3>::Constant(0.5 - side / 2), n, spmhd::Vec<3>::Constant(side / nb),
                                  m, 1000 * rho_b, 1.0, phys.hfact);
    }
    std::mt19937_64 rng(20240611u);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const double two_pi = 2 * std::numbers::pi;
    for (index_t a = 0; a < ps.size(); ++a) {
        const double jitter = 0.05 * ps.h[a] / phys.hfact;
        for (int k = 0; k < 3; ++k) ps.x(a, k) = box.wrap(k, ps.x(a, k) + jitter * uni(rng));
        const double x = ps.x(a, 0), y = ps.x(a, 1), z = ps.x(a, 2);
        ps.v(a, 0) = 0.1 * std::sin(two_pi * y) + 0.01 * uni(rng);
        ps.v(a, 1) = 0.1 * std::sin(two_pi * z) + 0.01 * uni(rng);
        ps.v(a, 2) = 0.1 * std::sin(two_pi * x) + 0.01 * uni(rng);
        const double B0 = std::sqrt(2 * (2.0 / 3.0) / 10.0);  // P = (gamma - 1) rho u = 2/3 at rho = 1
        ps.B(a, 0) = B0;
        ps.B(a, 1) = 0.5 * B0 * std::sin(two_pi * x);
        ps.B(a, 2) = 0.5 * B0 * std::cos(two_pi * y);
    }
    spmhd::setup::sort_along_morton_curve(ps, box);  // memory order along the Morton curve (neighbours close in memory)
    Sys sys(phys, box, std::move(ps));
    // the particles reordered along the Morton curve every reorder_interval steps, as a long run should be (the
    // A/B tool, scripts/ab-step.sh, also builds trees from before System::set_reorder_interval)
    if constexpr (requires { sys.set_reorder_interval(reorder_interval); }) sys.set_reorder_interval(reorder_interval);
    return sys;
}

/// Bytes resident in this process now (from /proc/self/statm; 0 where that is unavailable), after returning the
/// freed heap memory to the system where the C library can (glibc).
inline double resident_bytes() {
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    long pages = 0, resident = 0;
    const int got = std::fscanf(f, "%ld %ld", &pages, &resident);
    std::fclose(f);
    return got == 2 ? double(resident) * 4096.0 : 0;
}

/// Restart the kernel's count of the peak resident memory (writes 5 to /proc/self/clear_refs, Linux >= 4.0);
/// false where that is not possible.  With glibc, the heap memory freed so far (the set-up's temporaries) is first
/// returned to the system, so that the peak counts what is in use from here on.
inline bool reset_peak_resident() {
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
    std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
    if (!f) return false;
    const bool ok = std::fputs("5", f) >= 0;
    return std::fclose(f) == 0 && ok;
}

/// Peak resident bytes of this process since the last reset_peak_resident() (VmHWM of /proc/self/status; 0 where
/// that is unavailable).
inline double peak_resident_bytes() {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    long kib = -1;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
    std::fclose(f);
    return kib >= 0 ? double(kib) * 1024.0 : 0;
}

/// A system (with its symmetric list, System::neighbour_list()) built outside the timed loops and cached: Google
/// Benchmark runs every repetition of one benchmark before the next, so each (solver, set-up, size) is built once.
template <class Phys>
struct Fixture {
    using Sys = spmhd::System<Phys>;
    Fixture(int nx, Layout layout) : rss_before(resident_bytes()), sys(make_system<Phys>(nx, layout)),
                                     h_converged(sys.particles().h) {}
    double rss_before;           ///< resident bytes before the system was built
    Sys sys;
    Eigen::ArrayXd h_converged;  ///< h as the constructor solved it: the density benchmarks' starting point
    spmhd::Leapfrog stepper;
};

template <class Phys>
Fixture<Phys>& fixture(int nx, Layout layout) {
    static std::unique_ptr<Fixture<Phys>> live;
    static std::pair<int, Layout> key{0, Layout::uniform};
    if (!live || key != std::pair{nx, layout}) {
        live.reset();  // free the previous one first
        live = std::make_unique<Fixture<Phys>>(nx, layout);
        key = {nx, layout};
    }
    return *live;
}

inline void set_counters(benchmark::State& state, double particles, double pairs, double flops_per_pair) {
    using C = benchmark::Counter;
    state.counters["t_per_particle"] = C(particles, C::kIsIterationInvariantRate | C::kInvert);
    state.counters["t_per_pair"] = C(pairs, C::kIsIterationInvariantRate | C::kInvert);
    state.counters["particles_per_s"] = C(particles, C::kIsIterationInvariantRate);
    state.counters["pairs_per_s"] = C(pairs, C::kIsIterationInvariantRate);
    state.counters["gflops"] = C(pairs * flops_per_pair * 1e-9, C::kIsIterationInvariantRate);
    state.counters["neighbours"] = C(pairs / particles);
}

/// The lattice sizes of the goals: 32^3, 64^3, 100^3.
inline void sizes(benchmark::internal::Benchmark* b) {
    b->Arg(32)->Arg(64)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace bench
