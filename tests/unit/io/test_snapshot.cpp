// SPDX-License-Identifier: MIT
// HDF5 snapshots: the SWIFT/GADGET layout, a round trip of the written values, unit attributes, atomic writes,
// and refusal of truncated, corrupt and malformed files; the XDMF companion.
#include <catch2/catch.hpp>

#include <spmhd/io/snapshot.hpp>
#include <spmhd/io/xdmf.hpp>
#include <spmhd/spmhd.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Sod = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<>,
                         spmhd::dissipation::Conductivity>;
using BrioWu = spmhd::MHD<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<>,
                          spmhd::dissipation::Conductivity, spmhd::dissipation::Resistivity<>>;

std::string scratch(const std::string& name) {
    fs::create_directories("io_scratch/snapshot");  // one directory per test executable (ctest -j)
    return "io_scratch/snapshot/" + name;
}

std::vector<char> slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void spit(const std::string& path, const std::vector<char>& bytes) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
}
}  // namespace

TEST_CASE("snapshot: SWIFT layout and a bit-exact round trip of the fields (1D MHD)", "[io]") {
    BrioWu phys;
    phys.eos.gamma = 2.0;
    auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::brio_wu(32));
    spmhd::Leapfrog lf;
    for (int i = 0; i < 3; ++i) lf.step(sys);
    spmhd::io::RunInfo info;
    info.units = spmhd::io::Units::gravitational(1.989e33, 1.496e13);  // M_sun, au
    info.parameters = {{"nx", "32"}, {"problem", "brio-wu"}};
    const std::string path = scratch("mhd.hdf5");
    spmhd::io::write_snapshot(path, sys, info);
    CHECK_FALSE(fs::exists(path + ".tmp"));

    const auto s = spmhd::io::read_snapshot(path);
    const auto& ps = sys.particles();
    REQUIRE(s.n == std::uint64_t(ps.size()));
    CHECK(s.dim == 1);
    CHECK(s.vdim == 3);
    CHECK(s.time == sys.time());
    CHECK(s.step == 3);
    CHECK(s.parameters.at("problem") == "brio-wu");
    CHECK(s.parameters.at("Physics:gamma") == "2");
    CHECK(s.code.at("Code") == "spmhd");
    CHECK(s.units.length_cgs == 1.496e13);
    CHECK(s.code.at("Physics").find("spmhd::Physics<true, 1") != std::string::npos);
    const auto& x = s.field("Coordinates");
    const auto& rho = s.field("Density");
    const auto& B = s.field("MagneticField");
    const auto& ids = s.field("ParticleIDs");
    REQUIRE(x.cols == 3);
    REQUIRE(B.cols == 3);
    double worst_x = 0;
    for (std::size_t i = 0; i < s.n; ++i) {
        const auto a = spmhd::index_t(i);
        worst_x = std::max(worst_x, std::abs(x(i, 0) - ps.x(a, 0)));  // shifted by BoxLo and back: round-off
        CHECK(x(i, 1) == 0.0);
        CHECK(x(i, 2) == 0.0);
        CHECK(rho(i, 0) == ps.rho[a]);  // stored as written
        for (int k = 0; k < 3; ++k) CHECK(B(i, std::size_t(k)) == ps.B(a, k));
        CHECK(ids(i, 0) == double(i + 1));
    }
    CHECK(worst_x < 1e-15);
    for (const char* f : {"Velocities", "Masses", "InternalEnergy", "SmoothingLength", "Pressures", "MagneticDivergences",
                          "ResistivityParameters", "CleaningField", "CleaningSpeeds", "BoundaryFlags"})
        CHECK(s.fields.count(f) == 1);
    CHECK(s.fields.count("CurrentDensities") == 0);  // ideal MHD: no non-ideal fields

    // the header and unit attributes, as h5py/yt see them
    auto file = spmhd::io::h5::open_file(path);
    auto header = spmhd::io::h5::open_group(file.id(), "Header", path);
    CHECK(spmhd::io::h5::read_attribute<std::uint64_t>(header.id(), "NumPart_Total", "Header").size() == 6);
    CHECK(spmhd::io::h5::read_attribute<double>(header.id(), "MassTable", "Header").size() == 6);
    CHECK(spmhd::io::h5::read_string_attribute(header.id(), "Code", "Header") == "SWIFT");
    auto parts = spmhd::io::h5::open_group(file.id(), "PartType0", path);
    for (const auto& name : spmhd::io::h5::member_names(parts.id())) {
        spmhd::io::h5::Handle set{H5Dopen2(parts.id(), name.c_str(), H5P_DEFAULT), H5Dclose, name};
        INFO(name);
        CHECK(spmhd::io::h5::has_attribute(set.id(), "Conversion factor to CGS (not including cosmological corrections)"));
        CHECK(spmhd::io::h5::has_attribute(set.id(), "U_L exponent"));
        spmhd::io::h5::Handle plist{H5Dget_create_plist(set.id()), H5Pclose, "plist"};
        unsigned flags = 0;
        CHECK(H5Pget_filter_by_id2(plist.id(), H5Z_FILTER_FLETCHER32, &flags, nullptr, nullptr, 0, nullptr, nullptr) >= 0);
    }
    spmhd::io::h5::Handle density{H5Dopen2(parts.id(), "Density", H5P_DEFAULT), H5Dclose, "Density"};
    const double rho_cgs = spmhd::io::h5::read_scalar_attribute<double>(
        density.id(), "Conversion factor to CGS (not including cosmological corrections)", "Density");
    CHECK(rho_cgs == Approx(1.989e33 / 1.496e13).epsilon(1e-12));  // 1D: a mass per length
    auto units = spmhd::io::h5::open_group(file.id(), "Units", path);
    const double t_cgs = spmhd::io::h5::read_scalar_attribute<double>(units.id(), "Unit time in cgs (U_t)", "Units");
    CHECK(t_cgs == Approx(5.0226e6).epsilon(1e-3));  // sqrt(au^3 / (G M_sun)) = 1 yr / (2 pi)
}

TEST_CASE("units: the magnetic unit follows from mass, length and time (Gaussian)", "[io]") {
    const spmhd::io::Units u{2.0, 3.0, 5.0};
    CHECK(u.magnetic_cgs() == Approx(std::sqrt(4 * std::numbers::pi * 2.0 / 3.0) / 5.0).epsilon(1e-14));
    // B_code^2/2 is a pressure: (B_cgs)^2 / (8 pi) = P_unit B_code^2 / 2
    CHECK(u.magnetic_cgs() * u.magnetic_cgs() / (8 * std::numbers::pi) == Approx(u.pressure_cgs() / 2).epsilon(1e-14));
    CHECK(spmhd::io::cgs_expression(spmhd::io::dimensions::magnetic()) == "G");
    CHECK(spmhd::io::cgs_expression(spmhd::io::dimensions::velocity) == "cm s^-1");
    CHECK_THROWS_WITH((spmhd::io::Units{0.0, 1.0, 1.0}.validate()), Catch::Contains("must be finite and > 0"));
}

TEST_CASE("snapshot: truncated, corrupt and malformed files are refused by name", "[io]") {
    Sod phys;
    phys.eos.gamma = 1.4;
    auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::sod(64));
    // a value that occurs once in the file, so that the corruption below hits the Density dataset
    sys.particles().rho[5] = 1234.56789e-3;
    const std::string good = scratch("sod.hdf5");
    spmhd::io::write_snapshot(good, sys);
    REQUIRE_NOTHROW(spmhd::io::read_snapshot(good));
    const auto bytes = slurp(good);

    SECTION("missing") {
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(scratch("nope.hdf5")), Catch::Contains("nope.hdf5") && Catch::Contains("missing"));
    }
    SECTION("truncated") {
        const std::string bad = scratch("truncated.hdf5");
        spit(bad, std::vector<char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() / 2)));
        CHECK_THROWS_AS(spmhd::io::read_snapshot(bad), spmhd::io::h5::Error);
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("truncated.hdf5"));
    }
    SECTION("a flipped byte in the data fails the Fletcher-32 checksum") {
        const double needle = 1234.56789e-3;
        char pattern[8];
        std::memcpy(pattern, &needle, 8);
        auto corrupt = bytes;
        const auto it = std::search(corrupt.begin(), corrupt.end(), pattern, pattern + 8);
        REQUIRE(it != corrupt.end());
        it[3] = char(it[3] ^ 0x10);
        const std::string bad = scratch("corrupt.hdf5");
        spit(bad, corrupt);
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("Density") && Catch::Contains("corrupt"));
    }
    SECTION("a flipped byte in an attribute's value fails the object header's checksum") {
        spmhd::io::RunInfo info;
        info.units.length_cgs = 1.496e13;  // first stored in /Units (Header holds no such value)
        const std::string path = scratch("units.hdf5");
        spmhd::io::write_snapshot(path, sys, info);
        REQUIRE(spmhd::io::read_snapshot(path).units.length_cgs == 1.496e13);
        auto corrupt = slurp(path);
        char pattern[8];
        std::memcpy(pattern, &info.units.length_cgs, 8);
        const auto it = std::search(corrupt.begin(), corrupt.end(), pattern, pattern + 8);
        REQUIRE(it != corrupt.end());
        it[6] = char(it[6] ^ 0x01);  // a plausible wrong value: only a checksum can tell
        const std::string bad = scratch("corrupt_metadata.hdf5");
        spit(bad, corrupt);
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("Units") && Catch::Contains("corrupt_metadata.hdf5"));
    }
    SECTION("the HDF5 1.6 format (no metadata checksums) is refused before HDF5 parses it") {
        // write_snapshot's file with the superblock version byte set to 0, and a file written by HDF5's defaults
        auto old = bytes;
        REQUIRE(old.size() > 8);
        old[8] = 0;
        const std::string bad = scratch("v0.hdf5");
        spit(bad, old);
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("v0.hdf5") && Catch::Contains("1.6 file format"));
        const std::string plain = scratch("h5p_default.hdf5");
        {
            spmhd::io::h5::Handle f{H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create"};
            spmhd::io::h5::create_group(f.id(), "Header");
        }
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(plain), Catch::Contains("superblock version 0"));
        CHECK(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0);
    }
    SECTION("a field of the wrong length is refused before it is read") {
        // NumPart_ThisFile is checksummed: the mismatch is built through the API
        const std::string bad = scratch("short.hdf5");
        spmhd::io::write_snapshot(bad, sys);
        {
            spmhd::io::h5::Handle f{H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open"};
            spmhd::io::h5::Handle g{H5Gopen2(f.id(), "PartType0", H5P_DEFAULT), H5Gclose, "group"};
            REQUIRE(H5Ldelete(g.id(), "Masses", H5P_DEFAULT) >= 0);
            const std::vector<double> three{1, 2, 3};
            spmhd::io::h5::write_dataset(g.id(), "Masses", three.data(), 3, 1);
        }
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("Masses") && Catch::Contains("3 rows") &&
                                                             Catch::Contains("expected"));
    }
    SECTION("not HDF5 at all") {
        const std::string bad = scratch("text.hdf5");
        spit(bad, {'h', 'e', 'l', 'l', 'o'});
        CHECK_THROWS_WITH(spmhd::io::read_snapshot(bad), Catch::Contains("not an HDF5 file"));
    }
    SECTION("an unwritable destination leaves nothing behind") {
        CHECK_THROWS_AS(spmhd::io::write_snapshot(scratch("no/such/dir/s.hdf5"), sys), spmhd::io::h5::Error);
        CHECK_FALSE(fs::exists(scratch("no/such/dir/s.hdf5.tmp")));
    }
}

TEST_CASE("xdmf: a Polyvertex grid referencing every dataset of the snapshot", "[io]") {
    Sod phys;
    auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::sod(16));
    const std::string h5 = scratch("x.hdf5"), xmf = scratch("x.xmf");
    spmhd::io::write_snapshot(h5, sys);
    spmhd::io::write_xdmf(xmf, h5);
    const auto text = slurp(xmf);
    const std::string s(text.begin(), text.end());
    const auto n = std::to_string(sys.particles().size());
    CHECK(s.find("TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\"") != std::string::npos);
    CHECK(s.find("x.hdf5:/PartType0/Coordinates") != std::string::npos);
    CHECK(s.find("<Attribute Name=\"Density\" AttributeType=\"Scalar\"") != std::string::npos);
    CHECK(s.find("<Attribute Name=\"Velocities\" AttributeType=\"Vector\"") != std::string::npos);
    CHECK(s.find("NumberType=\"UInt\" Precision=\"8\"") != std::string::npos);  // ParticleIDs
}
