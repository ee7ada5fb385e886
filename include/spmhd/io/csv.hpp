// SPDX-License-Identifier: MIT
// CSV output of the driver contract: final.csv (one row per particle) and globals.csv (one row per step).
// Opt-in (pulls in <fstream>): not included by spmhd.hpp.
#pragma once

#include "spmhd/diagnostics/conservation.hpp"

#include <fstream>
#include <iomanip>
#include <stdexcept>
#include <string>
#include <vector>

namespace spmhd::io {

namespace detail {
inline const char* axis(int k) { return k == 0 ? "x" : k == 1 ? "y" : "z"; }
inline std::ofstream open(const std::string& path) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("spmhd::io: cannot open '" + path + "' for writing");
    f << std::setprecision(17);  // max_digits10: every double reads back exactly (byte-identical files = same bits)
    return f;
}
}  // namespace detail

/// Write every free particle: x [y z] vx [vy vz] rho u P h m alpha divv, then any extra columns
/// given as (name, per-particle values, indexed by the particles' present index).  The rows are in the order of
/// the particles' original_index (the set-up's order, where a run has reordered its particles: so that files of
/// runs with and without reordering match row by row).
template <class Sys>
void write_particles(const std::string& path, const Sys& sys,
                     const std::vector<std::pair<std::string, std::vector<double>>>& extra = {}) {
    const auto& ps = sys.particles();
    for (const auto& [name, col] : extra)  // indexed by particle (fixed ones included), so one value each
        if (col.size() != static_cast<std::size_t>(ps.size()))
            throw std::invalid_argument("spmhd::io::write_particles: column '" + name + "' has " +
                                        std::to_string(col.size()) + " values for " + std::to_string(ps.size()) +
                                        " particles");
    auto f = detail::open(path);
    for (int k = 0; k < Sys::dim; ++k) f << detail::axis(k) << ',';
    for (int k = 0; k < Sys::vdim; ++k) f << 'v' << detail::axis(k) << ',';
    f << "rho,u,P,h,m,alpha,divv";
    constexpr bool mhd = Sys::physics_type::magnetic;
    if constexpr (mhd) {
        for (int k = 0; k < Sys::vdim; ++k) f << ",B" << detail::axis(k);
        f << ",divB,alphaB";
    }
    for (const auto& [name, col] : extra) f << ',' << name;
    f << '\n';
    std::vector<index_t> by_original(static_cast<std::size_t>(ps.size()));  // row r: the particle set up r-th
    for (index_t a = 0; a < ps.size(); ++a) by_original[static_cast<std::size_t>(sys.original_index(a))] = a;
    for (const index_t a : by_original) {
        if (ps.is_fixed(a)) continue;
        for (int k = 0; k < Sys::dim; ++k) f << ps.x(a, k) << ',';
        for (int k = 0; k < Sys::vdim; ++k) f << ps.v(a, k) << ',';
        f << ps.rho[a] << ',' << ps.u[a] << ',' << ps.P[a] << ',' << ps.h[a] << ',' << ps.m[a] << ','
          << ps.alpha[a] << ',' << ps.divv[a];
        if constexpr (mhd) {
            for (int k = 0; k < Sys::vdim; ++k) f << ',' << ps.B(a, k);
            f << ',' << ps.divB[a] << ',' << ps.alphaB[a];
        }
        for (const auto& [name, col] : extra) f << ',' << col[static_cast<std::size_t>(a)];
        f << '\n';
    }
    if (!f) throw std::runtime_error("spmhd::io: writing '" + path + "' failed");
}

/// globals.csv: t, dt, ekin, etherm, etot, px [py pz], then extra columns; one row per call of write().
/// etot includes the magnetic energy emag (MHD drivers add emag and the div B measures as extra columns).
class GlobalsWriter {
public:
    template <int VDim>
    GlobalsWriter(const std::string& path, std::integral_constant<int, VDim>, std::vector<std::string> extra = {})
        : f_(detail::open(path)), extra_(extra.size()) {
        f_ << "t,dt,ekin,etherm,etot";
        for (int k = 0; k < VDim; ++k) f_ << ",p" << detail::axis(k);
        for (const auto& e : extra) f_ << ',' << e;
        f_ << '\n';
    }
    template <class Sys>
    void write(const Sys& sys, double dt, const std::vector<double>& extra = {}) {
        if (extra.size() != extra_) throw std::logic_error("spmhd::io::GlobalsWriter: wrong number of extra columns");
        const auto t = diagnostics::totals(sys.particles());
        f_ << sys.time() << ',' << dt << ',' << t.ekin << ',' << t.etherm << ',' << t.etot;
        for (int k = 0; k < Sys::vdim; ++k) f_ << ',' << t.momentum[k];
        for (double e : extra) f_ << ',' << e;
        f_ << '\n';
    }
    /// A row written verbatim (the rows of an earlier run continued after a restart).
    void raw(const std::string& row) { f_ << row << '\n'; }
    void flush() {
        f_.flush();
        if (!f_) throw std::runtime_error("spmhd::io: writing globals.csv failed");
    }

private:
    std::ofstream f_;
    std::size_t extra_;
};

}  // namespace spmhd::io
