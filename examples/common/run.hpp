// SPDX-License-Identifier: MIT
// The drivers' shared run loop: integrate to t_end, writing globals.csv every step and final.csv at the end, plus
// snapshots, checkpoints, restarts, progress lines and --dry-run for every driver.
#pragma once

#include "common/cli.hpp"

#include <spmhd/io/csv.hpp>
#include <spmhd/spmhd.hpp>
#include <spmhd/diagnostics/divb.hpp>
#include <spmhd/diagnostics/guards.hpp>
#if SPMHD_HAS_HDF5
#include <spmhd/io/checkpoint.hpp>
#include <spmhd/io/xdmf.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cli {

/// The --divb choices, in the order of the policies below.
inline const std::vector<std::string>& divb_choices() {
    static const std::vector<std::string> c{"none", "powell", "euler", "dedner", "constrained", "constrained-varspeed"};
    return c;
}

/// Call f.template operator()<Policy>() for the div B policy named by --divb.  AllowEuler: Euler potentials need a
/// set-up that provides them (only then is that branch instantiated).
template <bool AllowEuler, class F>
void dispatch_divb(const std::string& name, F&& f) {
    namespace d = spmhd::divb;
    if (name == "none") f.template operator()<d::None>();
    else if (name == "powell") f.template operator()<d::Powell>();
    else if (name == "euler") {
        if constexpr (AllowEuler) f.template operator()<d::EulerPotentials>();
        else throw UsageError("--divb euler is not available for this problem (its field has no periodic Euler potentials)");
    }
    else if (name == "dedner") f.template operator()<d::Dedner>();
    else if (name == "constrained") f.template operator()<d::Constrained>();
    else if (name == "constrained-varspeed") f.template operator()<d::ConstrainedVariableSpeed>();
    else throw UsageError("--divb: unknown scheme '" + name + "'");
}

namespace detail {

/// Stepper counters by name, for checkpoints (the only stepper state carried from one step to the next).
inline void save_counters(const spmhd::Leapfrog& s, std::map<std::string, double>& c) {
    c["stepper:force_evaluations"] = double(s.counters().force_evaluations);
}
inline void load_counters(spmhd::Leapfrog& s, const std::map<std::string, double>& c) {
    s.restore({long(c.at("stepper:force_evaluations"))});
}
inline void save_counters(const spmhd::SuperTimestepLeapfrog& s, std::map<std::string, double>& c) {
    const auto k = s.counters();
    c["stepper:force_evaluations"] = double(k.force_evaluations);
    c["stepper:density_evaluations"] = double(k.density_evaluations);
    c["stepper:diffusion_evaluations"] = double(k.diffusion_evaluations);
    c["stepper:super_steps"] = double(k.super_steps);
    c["stepper:max_stages_used"] = double(k.max_stages_used);
    c["stepper:explicit_steps"] = k.explicit_steps;
}
inline void load_counters(spmhd::SuperTimestepLeapfrog& s, const std::map<std::string, double>& c) {
    s.restore({long(c.at("stepper:force_evaluations")), long(c.at("stepper:density_evaluations")),
               long(c.at("stepper:diffusion_evaluations")), long(c.at("stepper:super_steps")),
               int(c.at("stepper:max_stages_used")), c.at("stepper:explicit_steps")});
}

/// An output stream at times k dt (k = 1, 2, ...) and at the end: `number` is the next file's number, `k` the next
/// time's index, `last` the time of the last file written.
struct Schedule {
    double dt = 0;
    long number = 0, k = 1;
    double last = -1;
    bool on() const noexcept { return dt > 0; }
    double next() const noexcept { return on() ? double(k) * dt : std::numeric_limits<double>::infinity(); }
    /// Due at time t (a scheduled time reached, or the end), and not already written at t.
    bool due(double t, bool at_end) const noexcept { return on() && t != last && (at_end || t >= next()); }
    void written(double t) noexcept {
        last = t;
        ++number;
        while (next() <= t) ++k;
    }
};

inline std::string numbered(const std::string& dir, const char* stem, long n, const char* ext) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%04ld", n);
    return dir + "/" + stem + buf + ext;
}

/// globals.csv rows up to time t of an earlier run in the same directory, to be continued after a restart.
/// Empty (start afresh) when the file is missing, has another header, or a row does not start with a number.
inline std::vector<std::string> rows_until(const std::string& path, const std::string& header, double t) {
    std::ifstream f(path);
    std::string line;
    std::vector<std::string> rows;
    if (!std::getline(f, line) || line != header) return rows;
    while (std::getline(f, line)) {
        char* end = nullptr;
        const double ti = std::strtod(line.c_str(), &end);
        if (end == line.c_str() || *end != ',') return {};
        if (ti > t) break;
        rows.push_back(line);
    }
    return rows;
}

inline std::string fmt_duration(double s) {
    char buf[32];
    if (!std::isfinite(s)) return "?";
    if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
    else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
}

}  // namespace detail

/// Evolve sys to t_end, writing DIR/globals.csv (a row per step, the first at t = 0) and DIR/final.csv, and
/// printing a one-line summary with the energy and momentum conservation errors.  `each_step(sys)` is called
/// after every step (e.g. to write a problem's own error file).  The run control of the driver's options
/// (cli::Parser::run_control) adds, through this one function, to every driver:
///   --snapshot-dt T    DIR/snapshot_NNNN.hdf5 and .xmf at t = 0, k T and t_end (HDF5 builds);
///   --checkpoint-dt T  DIR/checkpoint_NNNN.h5 at k T and t_end; --restart FILE continues from one;
///   --progress N       a line to stderr every N steps: t, step, dt, N, energy error, div B, ETA;
///   --dry-run          print the resolved configuration once the set-up is validated, and stop.
/// The steps land exactly on the output times (as on t_end), so a run's trajectory depends on its output
/// times: a restarted run matches an uninterrupted one with the same --snapshot-dt and --checkpoint-dt.
template <class Stepper, class Sys, class EachStep = spmhd::time::NullObserver>
void evolve_and_write_with(Stepper& stepper, Sys& sys, double t_end, const std::string& dir, EachStep&& each_step = {}) {
    constexpr bool mhd = Sys::physics_type::magnetic;
    const Parser* args = detail::active_parser();
    const RunControl rc = args ? args->run_control() : RunControl{};
    const bool first_run = !args || args->next_run() == 0;
    const bool files = rc.snapshot_dt > 0 || rc.checkpoint_dt > 0 || !rc.restart.empty();
    if (files && !first_run)
        throw UsageError("this driver runs several simulations in one process: --snapshot-dt, --checkpoint-dt and "
                         "--restart need a driver that runs one");
#if !SPMHD_HAS_HDF5
    if (files) throw UsageError("--snapshot-dt, --checkpoint-dt and --restart need HDF5: this build has none "
                                "(apt-get install libhdf5-dev, then reconfigure)");
#endif
    if (rc.dry_run) {
        if (args) args->print_config(std::cout);
        std::printf("# dry run: the set-up is valid (%lld particles, %dD, %s), t_end = %.6g; nothing was run or written\n",
                    static_cast<long long>(sys.particles().size()), Sys::dim, mhd ? "MHD" : "hydro", t_end);
        throw DryRunDone{};
    }
    auto start = spmhd::diagnostics::totals(sys.particles());
    detail::Schedule snaps{rc.snapshot_dt}, ckpts{rc.checkpoint_dt};
#if SPMHD_HAS_HDF5
    spmhd::io::RunInfo info;
    info.units = {rc.unit_mass, rc.unit_length, rc.unit_time};
    if (args)
        for (const auto& r : args->resolved()) info.parameters.emplace_back(r.name, r.value);
    info.parameters.emplace_back("Run:driver", args ? args->program() : std::string("unknown"));
    info.parameters.emplace_back("Run:t_end", spmhd::io::detail::number(t_end));
    if (!rc.restart.empty()) {  // the state of the checkpoint, exactly; nothing is recomputed
        const auto ck = spmhd::io::read_checkpoint<Sys::dim, Sys::vdim>(rc.restart);
        spmhd::io::restore(sys, ck, rc.restart);
        if (!(t_end >= double(sys.time())))
            throw UsageError("--tend " + detail::number(t_end) + " is before the time of " + rc.restart + " (t = " +
                             detail::number(double(sys.time())) + ")");
        struct Counters {  // a missing counter: a checkpoint not written by a driver
            const std::map<std::string, double>& map;
            const std::string& path;
            double at(const std::string& key) const {
                const auto it = map.find(key);
                if (it == map.end())
                    throw UsageError("--restart " + path + ": /Checkpoint/Counters has no '" + key +
                                     "' (not written by an spmhd driver)");
                return it->second;
            }
        } c{ck.state.counters, rc.restart};
        try {
            detail::load_counters(stepper, ck.state.counters);
        } catch (const std::out_of_range&) {
            throw UsageError("--restart " + rc.restart + ": /Checkpoint/Counters lacks this stepper's counters "
                             "(another stepper, or not written by an spmhd driver)");
        }
        start.etot = c.at("run:etot0");
        for (int k = 0; k < Sys::vdim; ++k) start.momentum[k] = c.at(std::string("run:p0_") + "xyz"[k]);
        if (snaps.dt == c.at("run:snapshot_dt")) {  // the same schedule continues
            snaps.number = long(c.at("run:snapshot_number"));
            snaps.k = long(c.at("run:snapshot_k"));
            snaps.last = c.at("run:snapshot_last");
        } else {  // a new interval: the next multiple of it after the restart time
            snaps.number = long(c.at("run:snapshot_number"));
            if (snaps.on()) snaps.k = long(std::floor(double(sys.time()) / snaps.dt)) + 1;
        }
        ckpts.number = long(c.at("run:checkpoint_number"));
        if (ckpts.dt == c.at("run:checkpoint_dt")) ckpts.k = long(c.at("run:checkpoint_k"));
        else if (ckpts.on()) ckpts.k = long(std::floor(double(sys.time()) / ckpts.dt)) + 1;
        ckpts.last = sys.time();
        std::fprintf(stderr, "%s: restarted from %s at t = %.17g, step %ld\n", args ? args->program().c_str() : "run",
                     rc.restart.c_str(), double(sys.time()), sys.steps());
    }
    auto write_snapshot = [&](const Sys& s) {
        const std::string path = detail::numbered(dir, "snapshot", snaps.number, ".hdf5");
        spmhd::io::write_snapshot(path, s, info);
        spmhd::io::write_xdmf(detail::numbered(dir, "snapshot", snaps.number, ".xmf"), path);
        snaps.written(s.time());
    };
    auto write_checkpoint = [&](const Sys& s) {
        spmhd::io::CheckpointState st;
        const auto ss = s.step_state();
        st.time = ss.time;
        st.timestep = ss.timestep;
        st.parabolic_timestep = ss.parabolic_timestep;
        st.steps = ss.steps;
        detail::save_counters(stepper, st.counters);
        const long number = ckpts.number;
        ckpts.written(s.time());  // the checkpoint records the schedule after itself
        auto& c = st.counters;
        c["run:etot0"] = start.etot;
        for (int k = 0; k < Sys::vdim; ++k) c[std::string("run:p0_") + "xyz"[k]] = start.momentum[k];
        c["run:snapshot_dt"] = snaps.dt;
        c["run:snapshot_number"] = double(snaps.number);
        c["run:snapshot_k"] = double(snaps.k);
        c["run:snapshot_last"] = snaps.last;
        c["run:checkpoint_dt"] = ckpts.dt;
        c["run:checkpoint_number"] = double(ckpts.number);
        c["run:checkpoint_k"] = double(ckpts.k);
        spmhd::io::write_checkpoint(detail::numbered(dir, "checkpoint", number, ".h5"), s, st, info);
    };
#else
    auto write_snapshot = [](const Sys&) {};
    auto write_checkpoint = [](const Sys&) {};
#endif

    std::vector<std::string> extra;
    if constexpr (mhd) extra = {"emag", "divB_mean", "divB_max", "ecleaning"};
    const std::string globals_path = dir + "/globals.csv";
    std::vector<std::string> kept;
    if (!rc.restart.empty()) {
        std::string header = "t,dt,ekin,etherm,etot";
        for (int k = 0; k < Sys::vdim; ++k) header += std::string(",p") + "xyz"[k];
        for (const auto& e : extra) header += "," + e;
        kept = detail::rows_until(globals_path, header, double(sys.time()));
    }
    spmhd::io::GlobalsWriter globals(globals_path, std::integral_constant<int, Sys::vdim>{}, extra);
    for (const auto& row : kept) globals.raw(row);
    const bool continuing = !kept.empty();  // the restart time's row is already there

    // Run guards (diagnostics/guards.hpp), checked after every step: warnings (div B measure above 0.1, energy drift
    // above 1%) go to stderr once; a time step below dt_min or collapsing (1e-6 of the largest so far) stops the run,
    // after final.csv, globals.csv and (with --checkpoint-dt or --snapshot-dt) a checkpoint are written: exit status 3.
    // The drivers do not stop on div B (the div B drivers study its growth).
    spmhd::diagnostics::GuardLimits guard_limits;
    guard_limits.divb_stop = std::numeric_limits<double>::infinity();
    spmhd::diagnostics::RunGuard guard(guard_limits);
    if (rc.restart.empty()) guard.start(sys);
    else guard.start(sys, start.etot);  // the energy of the original run's start, from the checkpoint
    const std::string program = args ? args->program() : std::string("run");

    const double t_begin = double(sys.time());
    const auto wall0 = std::chrono::steady_clock::now();
    double last_t = t_begin;
    bool segment_start = false;
    auto write_row = [&](const Sys& s) {
        if constexpr (mhd) {
            const auto e = spmhd::diagnostics::divb_error(s.particles());
            globals.write(s, s.time() - last_t,
                          {spmhd::diagnostics::totals(s.particles()).emag, e.mean, e.max, s.cleaning_energy()});
        } else {
            globals.write(s, s.time() - last_t);
        }
    };
    auto observe = [&](const Sys& s) {
        if (segment_start) {  // integrate_until's call before the first step of a segment: already written
            segment_start = false;
            return;
        }
        write_row(s);
        const bool stepped = s.time() > last_t;
        if (stepped) each_step(s);
        if (stepped) {
            const auto report = guard.check(s);
            for (const auto& e : report.events) std::fprintf(stderr, "%s: %s\n", program.c_str(), e.message.c_str());
            if (report.stop()) {  // nothing is lost: the state at the stop is written first
                globals.flush();
                spmhd::io::write_particles(dir + "/final.csv", s);
                if (ckpts.on() || snaps.on()) write_checkpoint(s);
                spmhd::diagnostics::RunGuard::raise(report);
            }
        }
        if (stepped && rc.progress > 0 && s.steps() % rc.progress == 0) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
            const double done = double(s.time()) - t_begin;
            const double eta = done > 0 ? wall / done * (t_end - double(s.time())) : std::numeric_limits<double>::infinity();
            const double etot = spmhd::diagnostics::totals(s.particles()).etot;
            std::string divb = "";
            if constexpr (mhd) {
                char buf[48];
                std::snprintf(buf, sizeof buf, "  divB %.2e", double(spmhd::diagnostics::divb_error(s.particles()).mean));
                divb = buf;
            }
            std::fprintf(stderr, "[%s] step %ld  t %.6g / %.6g (%.0f%%)  dt %.3e  N %lld  dE/E %.2e%s  ETA %s\n",
                         args ? args->program().c_str() : "run", s.steps(), double(s.time()), t_end,
                         t_end > 0 ? 100 * double(s.time()) / t_end : 100.0, double(s.time() - last_t),
                         static_cast<long long>(s.particles().size()),
                         std::abs(etot - start.etot) / std::max(std::abs(start.etot), 1e-300), divb.c_str(),
                         detail::fmt_duration(eta).c_str());
        }
        last_t = s.time();
    };
    if (!continuing) write_row(sys);  // the first row, dt = 0: t = 0, or the restart time in a new directory
    if (snaps.on() && rc.restart.empty()) write_snapshot(sys);  // t = 0
    while (true) {
        double target = std::min({t_end, snaps.next(), ckpts.next()});
        if (target > t_end * (1 - 1e-12)) target = t_end;  // an output time at t_end up to round-off: the end
        if (sys.time() < target) {
            segment_start = true;
            spmhd::time::integrate_until(stepper, sys, target, observe);
        }
        const bool at_end = !(sys.time() < t_end);
        if (snaps.due(sys.time(), at_end)) write_snapshot(sys);
        if (ckpts.due(sys.time(), at_end)) write_checkpoint(sys);
        if (at_end) break;
    }
    globals.flush();
    spmhd::io::write_particles(dir + "/final.csv", sys);
    const auto end = spmhd::diagnostics::totals(sys.particles());
    std::printf("t = %.6g after %ld steps, N = %lld; |dE|/E = %.3e, |dp|/sum(m|v|) = %.3e; wrote %s/final.csv\n",
                sys.time(), sys.steps(), static_cast<long long>(sys.particles().size()),
                std::abs(end.etot - start.etot) / std::abs(start.etot),
                (end.momentum - start.momentum).norm() / std::max(end.momentum_scale, 1e-300), dir.c_str());
}

/// One line on what a super-timestepped run took, beside what a fully explicit one would have.
inline void print_super_timestepping(const spmhd::SuperTimestepLeapfrog& s) {
    std::printf("super-timestepping (RKL2): %ld force evaluations, %ld density passes, %ld diffusion evaluations "
                "(%ld super-steps, at most %d stages); a fully explicit run: ~%.0f force evaluations\n",
                s.force_evaluations(), s.density_evaluations(), s.diffusion_evaluations(), s.super_steps(),
                s.max_stages_used(), s.explicit_steps());
}

template <class Sys, class EachStep = spmhd::time::NullObserver>
void evolve_and_write(Sys& sys, double t_end, const std::string& dir, EachStep&& each_step = {}) {
    spmhd::Leapfrog stepper;
    evolve_and_write_with(stepper, sys, t_end, dir, std::forward<EachStep>(each_step));
}

}  // namespace cli
