// SPDX-License-Identifier: MIT
// libFuzzer harness for the HDF5 snapshot reader (io::read_snapshot): any byte string, written to a file, must be
// read or refused with an exception; never a crash, a hang, a leak or undefined behaviour.
// Build (clang): clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fopenmp -I include
//   -I /usr/include/eigen3 -I /usr/include/hdf5/serial tests/fuzz/fuzz_snapshot_reader.cpp
//   -L /usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5 -o fuzz_snapshot_reader
// Run: ./fuzz_snapshot_reader -max_total_time=60 CORPUS_COPY tests/fuzz/corpus/snapshot
// Seed: tests/fuzz/corpus/snapshot/ holds a valid 8-particle snapshot (written by write_snapshot).
#define SPMHD_HAS_HDF5 1
#include <spmhd/io/snapshot.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <unistd.h>

namespace {
/// One scratch file per fuzzing process.
const std::string& scratch() {
    static const std::string path = "/tmp/spmhd_fuzz_snapshot_" + std::to_string(::getpid()) + ".hdf5";
    return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(scratch().c_str(), "wb");
    if (!f) return 0;
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const auto s = spmhd::io::read_snapshot(scratch());
        (void)s;
    } catch (const std::exception&) {
        // refused: the promised behaviour for a bad file
    }
    // every HDF5 handle the reader opened is closed again, on the error paths too
    const ssize_t open_objects = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (open_objects != 0) {
        std::fprintf(stderr, "fuzz_snapshot_reader: %zd HDF5 objects left open after read_snapshot\n", open_objects);
        std::abort();
    }
    return 0;
}
