// SPDX-License-Identifier: MIT
// Writes the seed corpus of fuzz_snapshot_reader with the current writer: a 15-particle 1D Sod tube as a snapshot
// (io::write_snapshot) and as a checkpoint (io::write_checkpoint), in HDF5's checksummed 1.10 format.  Run from the
// repository root (scripts/fuzz.sh does not; the seeds are committed):
//   g++ -std=c++20 -O1 -fopenmp -I include -I /usr/include/eigen3 -I /usr/include/hdf5/serial
//       tests/fuzz/make_seeds.cpp -L /usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5 -o /tmp/make_seeds
//   /tmp/make_seeds tests/fuzz/corpus
#define SPMHD_HAS_HDF5 1
#include <spmhd/io/checkpoint.hpp>
#include <spmhd/io/snapshot.hpp>
#include <spmhd/spmhd.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR (writes CORPUS_DIR/snapshot/sod15.{hdf5,h5})\n", argv[0]);
        return 2;
    }
    try {
        using Sod = spmhd::Hydro<1, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<>,
                                 spmhd::dissipation::Conductivity>;
        Sod phys;
        phys.eos.gamma = 1.4;
        auto sys = spmhd::setup::shock_tube(phys, spmhd::setup::sod(4));
        spmhd::io::RunInfo info;
        info.parameters = {{"nx", "4"}, {"problem", "sod"}};
        info.git_revision = "seed";
        // the corpus of the harness fuzz_snapshot_reader
        const std::filesystem::path dir = std::filesystem::path(argv[1]) / "snapshot_reader";
        std::filesystem::create_directories(dir);
        const std::string snapshot = (dir / "sod15.hdf5").string(), checkpoint = (dir / "sod15_checkpoint.h5").string();
        spmhd::io::write_snapshot(snapshot, sys, info);
        spmhd::io::CheckpointState state;
        state.counters = {{"run:next_snapshot", 1}};
        spmhd::io::write_checkpoint(checkpoint, sys, state, info);
        const auto s = spmhd::io::read_snapshot(snapshot);
        const auto c = spmhd::io::read_checkpoint<1, 1>(checkpoint);
        std::printf("%s: %llu particles, %ju bytes\n%s: %ju bytes\n", snapshot.c_str(),
                    static_cast<unsigned long long>(s.n), static_cast<std::uintmax_t>(std::filesystem::file_size(snapshot)),
                    checkpoint.c_str(), static_cast<std::uintmax_t>(std::filesystem::file_size(checkpoint)));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}
