// SPDX-License-Identifier: MIT
// HDF5 snapshots in the SWIFT flavour of the GADGET layout, which yt's `swift` frontend and swiftsimio read:
//   /Header        BoxSize, Dimension, Time, NumPart_ThisFile, NumPart_Total (6 entries each), MassTable, ...
//   /Units         "Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)", ...
//   /Parameters    every run parameter, as strings;  /Code  library, version, git revision, composed policy types
//   /PartType0     Coordinates (N x 3, zero-padded in 1D/2D), Velocities, Masses, ParticleIDs, Density,
//                  InternalEnergy, SmoothingLength, ... and the MHD, cleaning and non-ideal fields when present;
//                  each dataset chunked with a Fletcher-32 checksum and SWIFT's unit attributes.
// Coordinates are shifted so that the box starts at 0 (yt assumes [0, BoxSize]); Header/BoxLo holds the shift.
// The file is written under a temporary name and renamed, so a crash never leaves a half-written snapshot.
#pragma once

#include "spmhd/core/types.hpp"
#include "spmhd/divb/policies.hpp"
#include "spmhd/io/hdf5.hpp"
#include "spmhd/io/type_name.hpp"
#include "spmhd/io/units.hpp"
#include "spmhd/version.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifndef SPMHD_GIT_REVISION
#define SPMHD_GIT_REVISION "unknown"
#endif

namespace spmhd::io {

/// What a snapshot records besides the particles.
struct RunInfo {
    Units units{};
    std::vector<std::pair<std::string, std::string>> parameters{};  ///< every run parameter (name, value)
    std::string git_revision = SPMHD_GIT_REVISION;
};

namespace detail {

/// The box the snapshot describes: periodic directions as they are, open ones widened to hold every particle;
/// the padding directions of 1D/2D get the extent of x so that the box stays non-degenerate.
template <class Sys>
std::pair<std::array<double, 3>, std::array<double, 3>> snapshot_box(const Sys& sys) {
    std::array<double, 3> lo{}, size{};
    const auto& ps = sys.particles();
    for (int k = 0; k < Sys::dim; ++k) {
        double a = sys.box().lo[k], b = sys.box().hi[k];
        if (!sys.box().periodic[k] && ps.size() > 0) {
            a = std::min(a, double(ps.x.col(k).minCoeff()));
            b = std::max(b, double(ps.x.col(k).maxCoeff()));
        }
        lo[std::size_t(k)] = a;
        size[std::size_t(k)] = b - a;
    }
    for (int k = Sys::dim; k < 3; ++k) size[std::size_t(k)] = size[0];
    return {lo, size};
}

/// SWIFT's unit attributes on a dataset.
inline void unit_attributes(hid_t set, const Units& u, const Dimensions& d, const std::string& description) {
    h5::write_attribute(set, "U_M exponent", d.mass);
    h5::write_attribute(set, "U_L exponent", d.length);
    h5::write_attribute(set, "U_t exponent", d.time);
    h5::write_attribute(set, "U_I exponent", 0.0);
    h5::write_attribute(set, "U_T exponent", 0.0);
    h5::write_attribute(set, "h-scale exponent", 0.0);
    h5::write_attribute(set, "a-scale exponent", 0.0);
    const double f = u.to_cgs(d);
    h5::write_attribute(set, "Conversion factor to CGS (not including cosmological corrections)", f);
    h5::write_attribute(set, "Conversion factor to physical CGS (including cosmological corrections)", f);
    h5::write_attribute(set, "Expression for physical CGS units", cgs_expression(d));
    h5::write_attribute(set, "Description", description);
}

/// Writes an N x cols field from an Eigen column block (cols <= 3), padded with zeros to `width` columns.
template <class Cols>
void write_field(hid_t group, const std::string& name, const Cols& cols, int width, const Units& u,
                 const Dimensions& d, const std::string& description, const std::vector<double>& shift = {}) {
    const std::size_t n = std::size_t(cols.rows()), w = std::size_t(width);
    std::vector<double> buf(n * w, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < std::size_t(cols.cols()); ++k)
            buf[i * w + k] = double(cols(Eigen::Index(i), Eigen::Index(k))) - (k < shift.size() ? shift[k] : 0.0);
    const auto set = h5::write_dataset(group, name, buf.data(), n, w);
    unit_attributes(set.id(), u, d, description);
}

/// The shortest of %.15g, %.16g, %.17g that reads back as exactly x.
inline std::string number(double x) {
    char buf[32];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, x);
        if (std::strtod(buf, nullptr) == x) break;
    }
    return buf;
}

/// Header, Units, Parameters, Code, the SWIFT bookkeeping groups and /PartType0.
template <class Sys>
void write_snapshot_groups(hid_t file, const Sys& sys, const RunInfo& info) {
    using Phys = typename Sys::physics_type;
    constexpr int dim = Sys::dim;
    const auto& ps = sys.particles();
    const Units& u = info.units;
    u.validate();
    const auto n = std::uint64_t(ps.size());
    const auto [lo, size] = snapshot_box(sys);
    bool all_periodic = true;
    std::vector<std::int64_t> periodic(3, 0);
    for (int k = 0; k < dim; ++k) {
        periodic[std::size_t(k)] = sys.box().periodic[k] ? 1 : 0;
        all_periodic = all_periodic && sys.box().periodic[k];
    }
    {
        auto g = h5::create_group(file, "Header");
        h5::write_attribute(g.id(), "BoxSize", std::vector<double>(size.begin(), size.end()));
        h5::write_attribute(g.id(), "BoxLo", std::vector<double>(lo.begin(), lo.end()));
        h5::write_attribute(g.id(), "Periodic", periodic);
        h5::write_attribute(g.id(), "Dimension", std::int64_t(dim));
        h5::write_attribute(g.id(), "VectorComponents", std::int64_t(Sys::vdim));
        h5::write_attribute(g.id(), "Time", double(sys.time()));
        h5::write_attribute(g.id(), "Step", std::int64_t(sys.steps()));
        h5::write_attribute(g.id(), "Redshift", 0.0);
        h5::write_attribute(g.id(), "Scale-factor", 1.0);
        h5::write_attribute(g.id(), "NumPart_ThisFile", std::vector<std::uint64_t>{n, 0, 0, 0, 0, 0});
        h5::write_attribute(g.id(), "NumPart_Total", std::vector<std::uint64_t>{n, 0, 0, 0, 0, 0});
        h5::write_attribute(g.id(), "NumPart_Total_HighWord", std::vector<std::uint64_t>(6, 0));
        h5::write_attribute(g.id(), "MassTable", std::vector<double>(6, 0.0));  // 0: masses are per particle
        h5::write_attribute(g.id(), "Flag_Entropy_ICs", std::vector<std::int64_t>(6, 0));
        h5::write_attribute(g.id(), "NumFilesPerSnapshot", std::int64_t(1));
        h5::write_attribute(g.id(), "ThisFile", std::int64_t(0));
        h5::write_attribute(g.id(), "Code", "SWIFT");  // the layout's name: yt's swift frontend requires it
        h5::write_attribute(g.id(), "Writer", "spmhd");
    }
    {
        auto g = h5::create_group(file, "Units");
        h5::write_attribute(g.id(), "Unit mass in cgs (U_M)", u.mass_cgs);
        h5::write_attribute(g.id(), "Unit length in cgs (U_L)", u.length_cgs);
        h5::write_attribute(g.id(), "Unit time in cgs (U_t)", u.time_cgs);
        h5::write_attribute(g.id(), "Unit current in cgs (U_I)", 1.0);
        h5::write_attribute(g.id(), "Unit temperature in cgs (U_T)", 1.0);
        h5::write_attribute(g.id(), "Unit magnetic field in Gauss", u.magnetic_cgs());  // Gaussian, mu_0 = 1 code units
    }
    {
        auto g = h5::create_group(file, "Parameters");
        for (const auto& [k, v] : info.parameters) h5::write_attribute(g.id(), k, v);
        const auto& phys = sys.physics();
        h5::write_attribute(g.id(), "Physics:hfact", number(phys.hfact));
        h5::write_attribute(g.id(), "Physics:h_tolerance", number(phys.h_tolerance));
        h5::write_attribute(g.id(), "Physics:max_h_iterations", std::to_string(phys.max_h_iterations));
        h5::write_attribute(g.id(), "Physics:courant", number(phys.courant));
        h5::write_attribute(g.id(), "Physics:force_factor", number(phys.force_factor));
        if constexpr (requires { phys.eos.gamma; }) h5::write_attribute(g.id(), "Physics:gamma", number(phys.eos.gamma));
    }
    {
        auto g = h5::create_group(file, "Code");
        h5::write_attribute(g.id(), "Code", "spmhd");
        h5::write_attribute(g.id(), "Version", std::string(SPMHD_VERSION_STRING));
        h5::write_attribute(g.id(), "Git revision", info.git_revision);
        h5::write_attribute(g.id(), "Physics", type_name<Phys>());
        h5::write_attribute(g.id(), "Kernel", type_name<typename Phys::kernel_type>());
        h5::write_attribute(g.id(), "Equation of state", type_name<typename Phys::eos_type>());
    }
    {  // what yt's swift frontend reads besides the Header
        auto rt = h5::create_group(file, "RuntimePars");
        h5::write_attribute(rt.id(), "PeriodicBoundariesOn", std::int64_t(all_periodic ? 1 : 0));
        auto pol = h5::create_group(file, "Policy");
        h5::write_attribute(pol.id(), "cosmological integration", std::int64_t(0));
        h5::write_attribute(pol.id(), "hydro", std::int64_t(1));
        auto hs = h5::create_group(file, "HydroScheme");
        h5::write_attribute(hs.id(), "Scheme", Phys::magnetic ? "spmhd grad-h SPMHD (Price 2012)" : "spmhd grad-h SPH (Price 2012)");
        h5::write_attribute(hs.id(), "Kernel function", type_name<typename Phys::kernel_type>());
        h5::write_attribute(hs.id(), "Dimension", std::int64_t(dim));
        h5::write_attribute(hs.id(), "CFL parameter", sys.physics().courant);
        if constexpr (requires { sys.physics().eos.gamma; })
            h5::write_attribute(hs.id(), "Adiabatic index", sys.physics().eos.gamma);
        h5::create_group(file, "SubgridScheme");
    }
    namespace dm = dimensions;
    auto g = h5::create_group(file, "PartType0");
    const std::vector<double> shift(lo.begin(), lo.begin() + dim);
    write_field(g.id(), "Coordinates", ps.x, 3, u, dm::length, "Positions, shifted by -Header/BoxLo", shift);
    write_field(g.id(), "Velocities", ps.v, 3, u, dm::velocity, "Velocities");
    write_field(g.id(), "Masses", ps.m, 1, u, dm::mass, "Masses");
    {
        std::vector<std::uint64_t> ids(n);
        for (std::uint64_t i = 0; i < n; ++i) ids[i] = std::uint64_t(sys.original_index(index_t(i))) + 1;
        const auto set = h5::write_dataset(g.id(), "ParticleIDs", ids.data(), n, 1);
        unit_attributes(set.id(), u, dm::none,
                        "Particle index at the System's construction + 1: the same particle in every snapshot of a "
                        "run, whatever order reordering (System::set_reorder_interval) gave the arrays");
    }
    write_field(g.id(), "Density", ps.rho, 1, u, dm::density(dim), "SPH density sum_b m_b W(r_ab, h_a)");
    write_field(g.id(), "InternalEnergy", ps.u, 1, u, dm::specific_energy, "Specific internal energy");
    write_field(g.id(), "SmoothingLength", ps.h, 1, u, dm::length, "Smoothing length h (kernel support: R h)");
    write_field(g.id(), "Pressures", ps.P, 1, u, dm::pressure(dim), "Pressure from the equation of state");
    write_field(g.id(), "SoundSpeeds", ps.cs, 1, u, dm::velocity, "Sound speed");
    write_field(g.id(), "ViscosityParameters", ps.alpha, 1, u, dm::none, "Artificial viscosity alpha");
    write_field(g.id(), "VelocityDivergences", ps.divv, 1, u, dm::rate, "SPH div v");
    {
        std::vector<std::uint8_t> fixed(ps.fixed.begin(), ps.fixed.end());
        const auto set = h5::write_dataset(g.id(), "BoundaryFlags", fixed.data(), n, 1);
        unit_attributes(set.id(), u, dm::none, "1: boundary particle (held fixed), 0: free");
    }
    if constexpr (Phys::magnetic) {
        const Dimensions B = dm::magnetic(dim), gradB{B.mass, B.length - 1, B.time, true};
        write_field(g.id(), "MagneticField", ps.B, 3, u, B, "Magnetic field B (code units: magnetic pressure B^2/2)");
        write_field(g.id(), "MagneticDivergences", ps.divB, 1, u, gradB, "SPH div B (difference operator)");
        write_field(g.id(), "MagneticFieldGradients", ps.gradB, 1, u, gradB, "|grad B| (Frobenius norm)");
        write_field(g.id(), "ResistivityParameters", ps.alphaB, 1, u, dm::none, "Artificial resistivity alpha_B");
        constexpr divb::Kind k = Phys::divb_kind;
        if constexpr (k == divb::Kind::dedner || k == divb::Kind::constrained || k == divb::Kind::constrained_varspeed) {
            const bool over_c = k == divb::Kind::constrained_varspeed;
            write_field(g.id(), "CleaningField", ps.psi, 1, u, over_c ? B : Dimensions{B.mass, B.length + 1, B.time - 1, true},
                        over_c ? "Cleaning field psi/c_h" : "Cleaning field psi");
            write_field(g.id(), "CleaningSpeeds", ps.ch, 1, u, dm::velocity, "Cleaning speed c_h");
        }
        if constexpr (Phys::euler_potentials) {
            write_field(g.id(), "EulerPotentialAlpha", ps.euler_alpha, 1, u, dm::none, "Euler potential alpha_E");
            write_field(g.id(), "EulerPotentialBeta", ps.euler_beta, 1, u, dm::none, "Euler potential beta_E");
        }
        if constexpr (Phys::nonideal) {
            write_field(g.id(), "CurrentDensities", ps.J, 3, u, gradB, "J = curl B (difference curl)");
            write_field(g.id(), "NonIdealElectricFields", ps.D, 3, u, Dimensions{B.mass, B.length + 1, B.time - 1, true},
                        "D = eta_O J + eta_H J x Bhat - eta_A (J x Bhat) x Bhat");
            write_field(g.id(), "NonIdealDiffusivities", ps.eta, 1, u, dm::diffusivity, "Sum of |eta| of the non-ideal terms");
        }
    }
}

/// Runs write(file) on `path`.tmp, closes it, then renames it to `path`; on failure the temporary is removed.
template <class F>
void atomic_write(const std::string& path, F&& write) {
    const std::string tmp = path + ".tmp";
    try {
        h5::QuietErrors quiet;
        {
            auto file = h5::create_file(tmp);
            write(file.id());
            h5::check(H5Fflush(file.id(), H5F_SCOPE_GLOBAL), "cannot flush '" + tmp + "'");
        }
        std::error_code ec;
        std::filesystem::rename(tmp, path, ec);
        if (ec) throw h5::Error("spmhd::io: cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
    } catch (const h5::Error& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw h5::Error(std::string(e.what()) + " (writing '" + path + "')");
    }
}

}  // namespace detail

/// Write a snapshot of sys to `path` (SWIFT/GADGET layout above).  Throws h5::Error on failure.
template <class Sys>
void write_snapshot(const std::string& path, const Sys& sys, const RunInfo& info = {}) {
    detail::atomic_write(path, [&](hid_t file) { detail::write_snapshot_groups(file, sys, info); });
}

/// A snapshot read back.  Positions are un-shifted (Coordinates + BoxLo); vector fields keep their 3 columns.
struct Snapshot {
    std::string path;
    double time = 0;
    long long step = 0;
    int dim = 0, vdim = 0;
    std::uint64_t n = 0;
    std::array<double, 3> box_size{}, box_lo{};
    Units units{};                                     ///< /Units (mass, length, time in cgs)
    std::map<std::string, h5::Array2<double>> fields;  ///< every /PartType0 dataset, as doubles
    std::map<std::string, std::string> parameters, code;

    /// The field, or an h5::Error naming the file and the missing field.
    const h5::Array2<double>& field(const std::string& name) const {
        const auto it = fields.find(name);
        if (it == fields.end()) throw h5::Error("spmhd::io: snapshot '" + path + "' has no field '" + name + "'");
        return it->second;
    }
};

/// Read and check a snapshot: refuses (h5::Error, naming the file and the problem) a missing, truncated or
/// corrupt file (Fletcher-32 on the data, HDF5's metadata checksums on the headers), a file in a format without
/// metadata checksums (h5::check_format), missing groups or fields, bad units, attributes of the wrong type or size,
/// NumPart arrays not of 6 entries, and fields that are not plain numbers, not N x 1 to 3 for N =
/// NumPart_ThisFile[0], or not fully stored; each of these before any array is allocated.
inline Snapshot read_snapshot(const std::string& path) {
    Snapshot s;
    s.path = path;
    auto file = h5::open_file(path);
    const std::string where = "'" + path + "'";
    {
        auto g = h5::open_group(file.id(), "Header", path);
        const std::string hw = where + " /Header";
        const auto num = h5::read_attribute<std::uint64_t>(g.id(), "NumPart_ThisFile", hw);
        const auto total = h5::read_attribute<std::uint64_t>(g.id(), "NumPart_Total", hw);
        if (num.size() != 6 || total.size() != 6)
            throw h5::Error("spmhd::io: " + hw + ": NumPart_ThisFile and NumPart_Total must have 6 entries");
        s.n = num[0];
        s.time = h5::read_scalar_attribute<double>(g.id(), "Time", hw);
        s.dim = int(h5::read_scalar_attribute<std::int64_t>(g.id(), "Dimension", hw));
        if (s.dim < 1 || s.dim > 3) throw h5::Error("spmhd::io: " + hw + ": Dimension = " + std::to_string(s.dim));
        s.vdim = h5::has_attribute(g.id(), "VectorComponents")
                     ? int(h5::read_scalar_attribute<std::int64_t>(g.id(), "VectorComponents", hw)) : 3;
        if (s.vdim < 1 || s.vdim > 3) throw h5::Error("spmhd::io: " + hw + ": VectorComponents = " + std::to_string(s.vdim));
        if (h5::has_attribute(g.id(), "Step")) s.step = h5::read_scalar_attribute<std::int64_t>(g.id(), "Step", hw);
        const auto box = h5::read_attribute<double>(g.id(), "BoxSize", hw, 3);
        for (std::size_t k = 0; k < 3 && k < box.size(); ++k) s.box_size[k] = box[k];
        if (h5::has_attribute(g.id(), "BoxLo")) {
            const auto lo = h5::read_attribute<double>(g.id(), "BoxLo", hw, 3);
            for (std::size_t k = 0; k < 3 && k < lo.size(); ++k) s.box_lo[k] = lo[k];
        }
        if (!std::isfinite(s.time)) throw h5::Error("spmhd::io: " + hw + ": Time is not finite");
    }
    {
        auto g = h5::open_group(file.id(), "Units", path);
        const std::string uw = where + " /Units";
        s.units = {h5::read_scalar_attribute<double>(g.id(), "Unit mass in cgs (U_M)", uw),
                   h5::read_scalar_attribute<double>(g.id(), "Unit length in cgs (U_L)", uw),
                   h5::read_scalar_attribute<double>(g.id(), "Unit time in cgs (U_t)", uw)};
        try {
            s.units.validate();
        } catch (const std::invalid_argument& e) {
            throw h5::Error("spmhd::io: " + uw + ": " + e.what());
        }
    }
    if (h5::exists(file.id(), "Parameters")) {  // every run parameter: names not known in advance
        auto g = h5::open_group(file.id(), "Parameters", path);
        for (const auto& a : h5::attribute_names(g.id()))
            s.parameters[a] = h5::read_string_attribute(g.id(), a, where + " /Parameters");
    }
    if (h5::exists(file.id(), "Code")) {  // read by name: the attributes write_snapshot writes
        auto g = h5::open_group(file.id(), "Code", path);
        for (const char* a : {"Code", "Version", "Git revision", "Physics", "Kernel", "Equation of state"})
            if (h5::has_attribute(g.id(), a)) s.code[a] = h5::read_string_attribute(g.id(), a, where + " /Code");
    }
    auto g = h5::open_group(file.id(), "PartType0", path);
    // every field has NumPart_ThisFile[0] rows and at most 3 columns, checked before anything is allocated
    const h5::Expect shape{std::size_t(s.n), 3};
    if (std::uint64_t(shape.rows) != s.n) throw h5::Error("spmhd::io: " + where + ": NumPart_ThisFile[0] is too large");
    for (const auto& name : h5::member_names(g.id()))
        s.fields.emplace(name, h5::read_dataset<double>(g.id(), name, where + " /PartType0 (NumPart_ThisFile[0] = " +
                                                                          std::to_string(s.n) + ")", shape));
    for (const char* required : {"Coordinates", "Velocities", "Masses", "ParticleIDs", "Density", "InternalEnergy",
                                 "SmoothingLength"})
        s.field(required);
    if (s.field("Coordinates").cols != 3) throw h5::Error("spmhd::io: " + where + ": Coordinates must be N x 3");
    auto& x = s.fields["Coordinates"];
    for (std::size_t i = 0; i < x.rows; ++i)
        for (std::size_t k = 0; k < 3; ++k) x.values[i * 3 + k] += s.box_lo[k];
    return s;
}

}  // namespace spmhd::io
