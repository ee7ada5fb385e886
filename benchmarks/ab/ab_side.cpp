// SPDX-License-Identifier: MIT
// One side of scripts/ab-step.sh: the benchmark's MHD flow (benchmarks/common/fixture.hpp) built against one
// revision's include tree.  Compiled twice, with -Dspmhd=spmhd_<side> -Dbench=bench_<side> -DAB_SIDE=ab_<side> and
// that revision's include directory, so that both copies live in one process under different namespaces.
#include "common/fixture.hpp"

#include <array>
#include <chrono>
#include <memory>

namespace {
struct Flow {
    spmhd::System<bench::MhdPhys> sys;
    spmhd::Leapfrog stepper;
};
std::unique_ptr<Flow> flow;  // built on the first call
}  // namespace

/// One leapfrog step of this side's flow (nx^3 particles, clustered or uniform); returns the wall times of the step
/// and of System::phase_times()'s phases in ns per particle: {step, neighbours, density, force, update}.
std::array<double, 5> AB_SIDE(int nx, bool clustered) {
    if (!flow)
        flow = std::make_unique<Flow>(Flow{bench::make_system<bench::MhdPhys>(
                                               nx, clustered ? bench::Layout::clustered : bench::Layout::uniform),
                                           {}});
    auto& sys = flow->sys;
    sys.reset_phase_times();
    const auto t0 = std::chrono::steady_clock::now();
    flow->stepper.step(sys);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& t = sys.phase_times();
    const double per = 1e9 / double(sys.particles().size());
    return {wall * per, t.neighbours * per, t.density * per, t.force * per, t.update * per};
}
