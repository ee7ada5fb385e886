// SPDX-License-Identifier: MIT
// PhaseTimes: wall-clock seconds a System spent in each phase of its steps (for drivers that time one code
// against another; the benchmarks time the phases directly).
#pragma once

#include <chrono>

namespace spmhd {

/// Accumulated wall-clock time per phase, in seconds, since the last reset.
struct PhaseTimes {
    double neighbours = 0;  ///< cell grid and the symmetric neighbour list
    double density = 0;     ///< the h-rho iteration with grad-h terms and velocity gradients
    double force = 0;       ///< current density (non-ideal MHD) and the force loop
    double update = 0;      ///< equation of state, B from B/rho, time step, kicks, drifts, switch updates, reordering

    double total() const noexcept { return neighbours + density + force + update; }
};

namespace detail {
/// Adds the time from construction to destruction to `slot`.
class PhaseTimer {
public:
    explicit PhaseTimer(double& slot) noexcept : slot_(slot), start_(std::chrono::steady_clock::now()) {}
    ~PhaseTimer() { slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
    PhaseTimer(const PhaseTimer&) = delete;
    PhaseTimer& operator=(const PhaseTimer&) = delete;

private:
    double& slot_;
    std::chrono::steady_clock::time_point start_;
};
}  // namespace detail

}  // namespace spmhd
