// SPDX-License-Identifier: MIT
// Checkpoints: every ParticleData array and the time-step state come back bit for bit, and a run continued from a
// checkpoint repeats the uninterrupted run exactly (hydro with a switch, MHD with cleaning, super-timestepping, and
// a 2D run that reorders its particles, whose original indices the ParticleIDs carry); checkpoints of another run,
// snapshots, truncated files and ids that are not 1 .. N are refused by name.
#include <catch2/catch.hpp>

#include <spmhd/io/checkpoint.hpp>
#include <spmhd/spmhd.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Sod = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                         spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity>;
using BrioWu = spmhd::MHD<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<>,
                          spmhd::dissipation::Conductivity, spmhd::dissipation::Resistivity<>>;
using OhmicSts = spmhd::MHD<1, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas, spmhd::nonideal::Ohmic<>,
                            spmhd::nonideal::SuperTimestepping>;
using Sod2 = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                          spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity>;

std::string scratch(const std::string& name) {
    fs::create_directories("io_scratch/checkpoint");  // one directory per test executable (ctest -j)
    return "io_scratch/checkpoint/" + name;
}

/// Every array of two particle sets is bitwise equal (memcmp, so that -0 != 0 and NaN patterns count).
template <class PS>
void require_identical(PS& a, PS& b) {
    REQUIRE(a.size() == b.size());
    std::vector<std::pair<const void*, std::size_t>> left;  // data and size of each of a's arrays
    spmhd::io::for_each_particle_array(a, [&](const char*, const auto& arr) {
        left.emplace_back(arr.data(), std::size_t(arr.size()));
    });
    std::size_t k = 0;
    spmhd::io::for_each_particle_array(b, [&](const char* name, const auto& arr) {
        INFO("array " << name);
        const auto [data, size] = left[k++];
        REQUIRE(size == std::size_t(arr.size()));
        if (size > 0) CHECK(std::memcmp(data, arr.data(), sizeof(double) * size) == 0);  // (empty: data() may be null)
    });
    CHECK(a.fixed == b.fixed);
}

template <class Sys>
spmhd::io::CheckpointState state_of(const Sys& sys) {
    const auto s = sys.step_state();
    return {double(s.time), double(s.timestep), double(s.parabolic_timestep), s.steps, {}};
}

/// Every particle's original_index() in two Systems is the same.
template <class Sys>
void require_same_original_indices(const Sys& a, const Sys& b) {
    REQUIRE(a.particles().size() == b.particles().size());
    spmhd::index_t differ = 0;
    for (spmhd::index_t i = 0; i < a.particles().size(); ++i) differ += a.original_index(i) != b.original_index(i);
    CHECK(differ == 0);
}

/// Runs `make()` for 2n steps, and for n steps + checkpoint + restore into a fresh make() + n steps; the two final
/// states must agree bit for bit, and so must the particles' original indices (permuted where the run reorders its
/// particles), which the checkpoint's ParticleIDs carry.
template <class Stepper, class Make>
void check_continuation(Make make, int n, const std::string& file) {
    auto straight = make();
    Stepper s1;
    for (int i = 0; i < 2 * n; ++i) s1.step(straight);

    auto first = make();
    Stepper s2;
    for (int i = 0; i < n; ++i) s2.step(first);
    const std::string path = scratch(file);
    spmhd::io::write_checkpoint(path, first, state_of(first));
    auto resumed = make();  // a new set-up at t = 0, overwritten by the checkpoint
    const auto ck = spmhd::io::read_checkpoint<decltype(resumed)::dim, decltype(resumed)::vdim>(path);
    spmhd::io::restore(resumed, ck, path);
    require_identical(resumed.particles(), first.particles());
    require_same_original_indices(resumed, first);
    {
        const auto snap = spmhd::io::read_snapshot(path);
        const auto& ids = snap.field("ParticleIDs");
        spmhd::index_t wrong = 0;
        for (spmhd::index_t a = 0; a < first.particles().size(); ++a)
            wrong += ids.values[std::size_t(a)] != double(first.original_index(a) + 1);
        CHECK(wrong == 0);
    }
    if constexpr (!decltype(first)::physics_type::nonideal) {  // the fields such a solver never reads stay released
        CHECK(first.particles().J.rows() == 0);
        CHECK(resumed.particles().D.rows() == 0);
        CHECK(resumed.particles().eta.rows() == 0);
    } else {
        CHECK(resumed.particles().J.rows() == resumed.particles().size());
    }
    if constexpr (!decltype(first)::physics_type::euler_potentials) {
        CHECK(first.particles().euler_alpha.rows() == 0);
        CHECK(resumed.particles().euler_beta.rows() == 0);
    } else {
        CHECK(resumed.particles().euler_alpha.rows() == resumed.particles().size());
    }
    CHECK(resumed.time() == first.time());
    CHECK(resumed.timestep() == first.timestep());
    CHECK(resumed.steps() == long(n));
    Stepper s3;
    for (int i = 0; i < n; ++i) s3.step(resumed);
    require_identical(resumed.particles(), straight.particles());
    require_same_original_indices(resumed, straight);
    CHECK(resumed.time() == straight.time());
    CHECK(resumed.steps() == straight.steps());
    CHECK(resumed.time() > 0);
}
}  // namespace

TEST_CASE("checkpoint: a continued run repeats the uninterrupted one bit for bit", "[io]") {
    SECTION("hydro, Cullen & Dehnen switch (alpha and div v history in the state)") {
        check_continuation<spmhd::Leapfrog>([] {
            Sod phys;
            phys.eos.gamma = 1.4;
            return spmhd::setup::shock_tube(phys, spmhd::setup::sod(64));
        }, 15, "sod.h5");
    }
    SECTION("MHD with constrained cleaning (B/rho and psi/c_h in the state)") {
        check_continuation<spmhd::Leapfrog>([] {
            BrioWu phys;
            phys.eos.gamma = 2.0;
            return spmhd::setup::shock_tube(phys, spmhd::setup::brio_wu(64));
        }, 15, "bw.h5");
    }
    SECTION("super-timestepped Ohmic diffusion (RKL2)") {
        check_continuation<spmhd::SuperTimestepLeapfrog>([] {
            OhmicSts phys;
            std::get<0>(phys.terms).coefficient.eta = 0.05;
            typename spmhd::System<OhmicSts>::particles_type ps;
            const int nx = 32;
            spmhd::setup::add_lattice(ps, spmhd::Vec<1>::Zero(), std::array<spmhd::index_t, 1>{nx},
                                      spmhd::Vec<1>::Constant(1.0 / nx), 1.0 / nx, 1.0, phys.eos.energy(1.0, 1.0),
                                      phys.hfact);
            for (spmhd::index_t a = 0; a < ps.size(); ++a) ps.B(a, 1) = 0.1 * std::sin(2 * std::numbers::pi * ps.x(a, 0));
            return spmhd::System<OhmicSts>(phys, spmhd::Box<1>::fully_periodic(spmhd::Vec<1>::Zero(), spmhd::Vec<1>::Ones()), ps);
        }, 5, "ohmic.h5");
    }
    SECTION("2D hydro reordered along the Morton curve every 3 steps (original indices in ParticleIDs)") {
        check_continuation<spmhd::Leapfrog>([] {
            Sod2 phys;
            phys.eos.gamma = 1.4;
            auto params = spmhd::setup::sod(32);
            params.n_transverse = 16;
            auto sys = spmhd::setup::shock_tube(phys, params);
            sys.set_reorder_interval(3);
            return sys;
        }, 7, "sod2_reordered.h5");
    }
}

TEST_CASE("checkpoint: counters, refusals of other runs, snapshots and truncated files", "[io]") {
    Sod phys;
    phys.eos.gamma = 1.4;
    auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::sod(32));
    spmhd::Leapfrog lf;
    for (int i = 0; i < 3; ++i) lf.step(sys);
    auto st = state_of(sys);
    st.counters["stepper:force_evaluations"] = double(lf.force_evaluations());
    const std::string path = scratch("counters.h5");
    spmhd::io::RunInfo info;
    info.parameters = {{"nx", "32"}, {"gamma", "1.4"}, {"Run:driver", "sod_test"}};
    spmhd::io::write_checkpoint(path, sys, st, info);
    const auto ck = spmhd::io::read_checkpoint<1, 1>(path);
    CHECK(ck.state.counters.at("stepper:force_evaluations") == 3.0);
    // the run configuration (/Parameters) comes back: the caller's entries as written, and the physics' own
    for (const auto& [name, value] : info.parameters) {
        INFO("/Parameters " << name);
        REQUIRE(ck.parameters.count(name) == 1);
        CHECK(ck.parameters.at(name) == value);
    }
    REQUIRE(ck.parameters.count("Physics:hfact") == 1);
    CHECK(std::stod(ck.parameters.at("Physics:hfact")) == phys.hfact);
    CHECK(ck.state.steps == 3);
    CHECK(ck.physics == spmhd::io::type_name<Sod>());
    CHECK(spmhd::io::read_snapshot(path).n == std::uint64_t(sys.particles().size()));  // a checkpoint is a snapshot

    SECTION("another composition") {
        using Other = spmhd::Hydro<1, spmhd::kernel::QuinticSpline, spmhd::eos::IdealGas,
                                   spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                                   spmhd::dissipation::Conductivity>;
        auto other = spmhd::setup::shock_tube(Other{}, spmhd::setup::sod(32));
        CHECK_THROWS_WITH(spmhd::io::restore(other, ck, path), Catch::Contains("another physics composition"));
    }
    SECTION("another particle count") {
        auto bigger = spmhd::setup::shock_tube(phys, spmhd::setup::sod(48));
        CHECK_THROWS_WITH(spmhd::io::restore(bigger, ck, path), Catch::Contains("particles"));
    }
    SECTION("other dimensions") {
        CHECK_THROWS_WITH((spmhd::io::read_checkpoint<2, 2>(path)), Catch::Contains("1D run"));
    }
    SECTION("a snapshot is not a checkpoint") {
        const std::string snap = scratch("plain.hdf5");
        spmhd::io::write_snapshot(snap, sys);
        CHECK_THROWS_WITH((spmhd::io::read_checkpoint<1, 1>(snap)), Catch::Contains("not a checkpoint"));
    }
    SECTION("ParticleIDs that are not 1 .. N, each once") {
        const std::string bad = scratch("repeated_ids.h5");
        spmhd::io::write_checkpoint(bad, sys, st);
        {
            spmhd::io::h5::Handle f{H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open"};
            spmhd::io::h5::Handle g{H5Gopen2(f.id(), "PartType0", H5P_DEFAULT), H5Gclose, "group"};
            REQUIRE(H5Ldelete(g.id(), "ParticleIDs", H5P_DEFAULT) >= 0);
            std::vector<std::uint64_t> ids(std::size_t(sys.particles().size()));
            for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i + 1;
            ids[4] = 2;
            spmhd::io::h5::write_dataset(g.id(), "ParticleIDs", ids.data(), ids.size(), 1);
        }
        CHECK_THROWS_WITH((spmhd::io::read_checkpoint<1, 1>(bad)),
                          Catch::Contains("ParticleIDs") && Catch::Contains("particle 4") &&
                              Catch::Contains("a second time"));
    }
    SECTION("a tree state that no build gives (/Checkpoint/Tree)") {
        const auto ids = [&](bool keys) {  // rewrite Keys (swapped: unsorted) or Order (a particle twice)
            const std::string bad = scratch(keys ? "unsorted_keys.h5" : "repeated_order.h5");
            spmhd::io::write_checkpoint(bad, sys, st);
            spmhd::io::h5::Handle f{H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open"};
            spmhd::io::h5::Handle g{H5Gopen2(f.id(), "Checkpoint/Tree", H5P_DEFAULT), H5Gclose, "group"};
            const char* name = keys ? "Keys" : "Order";
            auto v = spmhd::io::h5::read_dataset<std::uint64_t>(g.id(), name, bad, {spmhd::io::h5::Expect::any_rows, 1});
            REQUIRE(v.rows == std::size_t(sys.particles().size()));
            if (keys) std::swap(v.values[3], v.values[v.rows - 1]);
            else v.values[5] = v.values[6];
            REQUIRE(H5Ldelete(g.id(), name, H5P_DEFAULT) >= 0);
            spmhd::io::h5::write_dataset(g.id(), name, v.values.data(), v.values.size(), 1);
            return bad;
        };
        const std::string unsorted = ids(true), repeated = ids(false);
        CHECK_THROWS_WITH((spmhd::io::read_checkpoint<1, 1>(unsorted)),
                          Catch::Contains("/Checkpoint/Tree") && Catch::Contains("not sorted"));
        CHECK_THROWS_WITH((spmhd::io::read_checkpoint<1, 1>(repeated)),
                          Catch::Contains("/Checkpoint/Tree") && Catch::Contains("not a permutation"));
    }
    SECTION("truncated") {
        std::ifstream in(path, std::ios::binary);
        std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        const std::string bad = scratch("truncated.h5");
        std::ofstream(bad, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() * 3 / 4));
        CHECK_THROWS_AS((spmhd::io::read_checkpoint<1, 1>(bad)), spmhd::io::h5::Error);
    }
}
