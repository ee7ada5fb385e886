// SPDX-License-Identifier: MIT
// libFuzzer harness for the HDF5 readers: any byte string, written to a file, is read with io::read_snapshot and
// with io::read_checkpoint<1, 1> (as --restart does).  Each must read the file or refuse it with an h5::Error (any
// other exception escapes and is reported as a crash) and leave no HDF5 object open; never a crash, a hang, a leak
// or undefined behaviour.  Built and run by scripts/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined).
// Seeds: tests/fuzz/corpus/snapshot_reader/ (written by tests/fuzz/make_seeds.cpp); past findings, run first:
// tests/fuzz/regressions/snapshot_reader/.
#define SPMHD_HAS_HDF5 1
#include <spmhd/io/checkpoint.hpp>
#include <spmhd/io/snapshot.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace {
/// One scratch file per fuzzing process.
const std::string& scratch() {
    static const std::string path = "/tmp/spmhd_fuzz_snapshot_" + std::to_string(::getpid()) + ".hdf5";
    return path;
}

/// Every HDF5 object the readers opened is closed again, on the error paths too.
void check_nothing_open(const char* reader) {
    const ssize_t open_objects = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (open_objects != 0) {
        std::fprintf(stderr, "fuzz_snapshot_reader: %zd HDF5 objects left open by %s\n", open_objects, reader);
        std::abort();
    }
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
    } catch (const spmhd::io::h5::Error&) {
        // refused: the promised behaviour for a bad file
    }
    check_nothing_open("read_snapshot");
    try {
        const auto c = spmhd::io::read_checkpoint<1, 1>(scratch());
        (void)c;
    } catch (const spmhd::io::h5::Error&) {
    }
    check_nothing_open("read_checkpoint");
    return 0;
}
