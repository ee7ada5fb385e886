// SPDX-License-Identifier: MIT
// RunGuard: checks after each step that a run is still trustworthy (time step, div B, energy) and says when to
// warn and when to stop; the caller decides what to write before stopping.
#pragma once

#include "spmhd/core/errors.hpp"
#include "spmhd/diagnostics/conservation.hpp"
#include "spmhd/diagnostics/divb.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace spmhd::diagnostics {

/// Thresholds of the guards.  A guard is off when its threshold is 0 (dt guards) or infinity (the others).
struct GuardLimits {
    double dt_min = 0;          ///< stop when the next time step dt < dt_min (absolute)
    double dt_collapse = 1e-6;  ///< stop when dt < dt_collapse x the largest dt seen so far (a collapsing step)
    double divb_warn = 0.1;     ///< warn when the div B measure, mean h|div B|/|B| (Price 2012 sec. 4.6), exceeds this
    double divb_stop = 1.0;     ///< stop when it exceeds this (order unity: the field is no longer meaningful)
    double energy_warn = 1e-2;  ///< warn when |E - E0| / |E0| exceeds this (E: kinetic + thermal + magnetic + cleaning)

    /// Throws InputError naming the limit when one is out of range.
    void validate() const {
        auto bad = [](const char* name, double v, const char* rule) {
            throw InputError(spmhd::detail::cat("spmhd::diagnostics::GuardLimits: ", name, " = ", v, " ", rule));
        };
        if (!(dt_min >= 0) || !std::isfinite(dt_min)) bad("dt_min", dt_min, "must be finite and >= 0");
        if (!(dt_collapse >= 0 && dt_collapse < 1)) bad("dt_collapse", dt_collapse, "must be in [0, 1)");
        if (!(divb_warn > 0)) bad("divb_warn", divb_warn, "must be > 0 (infinity: off)");
        if (!(divb_stop >= divb_warn)) bad("divb_stop", divb_stop, "must be >= divb_warn");
        if (!(energy_warn > 0)) bad("energy_warn", energy_warn, "must be > 0 (infinity: off)");
    }
};

enum class GuardLevel { ok = 0, warning = 1, stop = 2 };

/// One guard firing: which guard, at what time and step, its value against its threshold, and a sentence.
struct GuardEvent {
    GuardLevel level = GuardLevel::ok;
    std::string guard;  ///< "dt_min", "dt_collapse", "divb" or "energy"
    double value = 0, threshold = 0, time = 0;
    long step = 0;
    std::string message;
};

/// What one check() found: the worst level and the events that fired in this call (each warning fires once per
/// run; a stop fires on every check while its condition holds).
struct GuardReport {
    GuardLevel level = GuardLevel::ok;
    std::vector<GuardEvent> events;
    bool stop() const noexcept { return level == GuardLevel::stop; }
};

/// Guards checked after each step of a run (the time step, div B and energy).  Usage in a driver loop:
///   RunGuard guard(limits);
///   guard.start(sys);                                 // reference energy, first dt (restart: start(sys, E0))
///   ... after each step:
///   const GuardReport r = guard.check(sys);
///   for (const auto& e : r.events) log(e.message);    // warnings and stops, once each
///   if (r.stop()) { write_final_snapshot(sys); guard.raise(r); }   // raise() throws PhysicsError
/// Not here, because System itself throws PhysicsError at once (naming the particle): a negative or non-finite
/// u, x, v or B (System::end_step), a non-finite rate or a timestep <= 0 (compute_rates), and an h iteration that
/// does not converge (compute_density: particle, neighbour count and its last h values).
class RunGuard {
public:
    explicit RunGuard(GuardLimits limits = {}) : limits_(limits) { limits_.validate(); }

    const GuardLimits& limits() const noexcept { return limits_; }

    /// Take the reference state: E0 and the first dt.  check() calls it if it was not called.
    template <class Sys>
    void start(const Sys& sys) { start(sys, energy(sys)); }
    /// The same with a given E0, e.g. the initial energy recorded in a checkpoint when a run is restarted.
    template <class Sys>
    void start(const Sys& sys, double e0) {
        e0_ = e0;
        dt_max_ = double(sys.timestep());
        started_ = true;
    }

    /// Check the state after a step; sys.timestep() is the next step's stable dt.
    template <class Sys>
    GuardReport check(const Sys& sys) {
        if (!started_) start(sys);
        GuardReport r;
        const double t = double(sys.time());
        const long step = sys.steps();
        auto fire = [&](GuardLevel level, const char* guard, double value, double threshold, const std::string& what) {
            GuardEvent e{level, guard, value, threshold, t, step,
                         spmhd::detail::cat(level == GuardLevel::stop ? "stop" : "warning", ": ", what, " at t = ", t,
                                            " (step ", step, ")")};
            r.level = std::max(r.level, level);
            r.events.push_back(e);
            history_.push_back(std::move(e));
        };
        // time step: below the floor, or collapsed relative to the largest seen
        const double dt = double(sys.timestep());
        dt_max_ = std::max(dt_max_, dt);
        if (limits_.dt_min > 0 && !(dt >= limits_.dt_min))
            fire(GuardLevel::stop, "dt_min", dt, limits_.dt_min,
                 spmhd::detail::cat("the time step ", dt, " is below the minimum dt_min = ", limits_.dt_min));
        if (limits_.dt_collapse > 0 && !(dt >= limits_.dt_collapse * dt_max_))
            fire(GuardLevel::stop, "dt_collapse", dt, limits_.dt_collapse * dt_max_,
                 spmhd::detail::cat("the time step collapsed to ", dt, ", below dt_collapse = ", limits_.dt_collapse,
                                    " x the largest step ", dt_max_));
        // div B (MHD): warn once, then stop
        if constexpr (Sys::physics_type::magnetic) {
            const double d = divb_error(sys.particles()).mean;
            if (!(d <= limits_.divb_stop))
                fire(GuardLevel::stop, "divb", d, limits_.divb_stop,
                     spmhd::detail::cat("the div B measure mean h|div B|/|B| = ", d, " exceeds divb_stop = ",
                                        limits_.divb_stop));
            else if (d > limits_.divb_warn && !divb_warned_) {
                divb_warned_ = true;
                fire(GuardLevel::warning, "divb", d, limits_.divb_warn,
                     spmhd::detail::cat("the div B measure mean h|div B|/|B| = ", d, " exceeds divb_warn = ",
                                        limits_.divb_warn));
            }
        }
        // energy drift: warn once
        const double e = energy(sys), drift = std::abs(e - e0_) / std::max(std::abs(e0_), std::numeric_limits<double>::min());
        if (!energy_warned_ && !(drift <= limits_.energy_warn)) {
            energy_warned_ = true;
            fire(GuardLevel::warning, "energy", drift, limits_.energy_warn,
                 spmhd::detail::cat("the total energy drifted by |E - E0|/|E0| = ", drift, " (E0 = ", e0_, ", E = ", e,
                                    "), above energy_warn = ", limits_.energy_warn));
        }
        return r;
    }

    /// Throws PhysicsError with the message of the report's first stop event (call after writing what must not
    /// be lost).
    [[noreturn]] static void raise(const GuardReport& r) {
        for (const auto& e : r.events)
            if (e.level == GuardLevel::stop) throw PhysicsError("spmhd::RunGuard: " + e.message);
        throw PhysicsError("spmhd::RunGuard: raise() called without a stop event");
    }

    /// Every event since construction, in order.
    const std::vector<GuardEvent>& history() const noexcept { return history_; }

    /// Total energy E = kinetic + thermal + magnetic (+ the cleaning field's energy where the System has one) of
    /// the free particles, summed in index order.
    template <class Sys>
    static double energy(const Sys& sys) {
        double e = double(totals(sys.particles()).etot);
        if constexpr (requires { sys.cleaning_energy(); }) e += double(sys.cleaning_energy());
        return e;
    }

private:
    GuardLimits limits_;
    double e0_ = 0, dt_max_ = 0;
    bool started_ = false, divb_warned_ = false, energy_warned_ = false;
    std::vector<GuardEvent> history_;
};

}  // namespace spmhd::diagnostics
