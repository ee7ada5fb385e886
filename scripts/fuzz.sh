#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build the libFuzzer harnesses tests/fuzz/fuzz_<name>.cpp with clang (-fsanitize=fuzzer,address,undefined), run
# each first on its past findings (tests/fuzz/regressions/<name>/, every file must be read or refused), then fuzz it
# for FUZZ_SECONDS on a copy of its seed corpus (tests/fuzz/corpus/<name>/).
#   fuzz_snapshot_reader  any bytes as an HDF5 file to io::read_snapshot and io::read_checkpoint<1, 1>
#   fuzz_config_file      any bytes as a --config TOML file to the drivers' cli::Parser (shock_tube's options)
# Exit status: 0 when no harness found a crash, hang (-timeout=10 s per input), leak or out-of-memory (2 GB);
# otherwise 1, with the input kept in BUILD_DIR as crash-*, timeout-*, leak-* or oom-*.  Leaks inside libhdf5 itself
# are suppressed by .ci/lsan.supp (tests/fuzz/README.md says which).  Run lengths and findings: tests/fuzz/README.md.
# Environment: BUILD_DIR (default build-fuzz), FUZZ_SECONDS (default 60), CXX (default clang++).
# Needs clang, its runtime libraries (Debian: libclang-rt-14-dev), libhdf5-dev, libtomlplusplus-dev, libeigen3-dev
# (scripts/install-deps.sh installs them).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${BUILD_DIR:-build-fuzz}"
seconds="${FUZZ_SECONDS:-60}"
cxx="${CXX:-clang++}"
mkdir -p "$build_dir"
hdf5_inc=/usr/include/hdf5/serial
hdf5_lib=/usr/lib/x86_64-linux-gnu/hdf5/serial
export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
flags=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Wall -Wextra -Wpedantic -Werror
       -I include -I /usr/include/eigen3)
status=0
for harness in tests/fuzz/fuzz_*.cpp; do
    name="$(basename "$harness" .cpp)"
    short="${name#fuzz_}"
    case "$name" in
        fuzz_snapshot_reader) sources=(-fopenmp -I "$hdf5_inc" "$harness" -L "$hdf5_lib" -lhdf5) ;;
        fuzz_config_file) sources=(-I examples -DSPMHD_HAVE_TOML=1 "$harness" examples/common/config_file.cpp) ;;
        *) echo "fuzz.sh: no build rule for $harness" >&2; exit 1 ;;
    esac
    echo "== $name: building"
    "$cxx" "${flags[@]}" "${sources[@]}" -o "$build_dir/$name"
    regressions=(tests/fuzz/regressions/"$short"/*)
    if [ -e "${regressions[0]}" ]; then
        echo "== $name: ${#regressions[@]} past findings (tests/fuzz/regressions/$short)"
        if ! "$build_dir/$name" -timeout=10 -rss_limit_mb=2048 "${regressions[@]}" >"$build_dir/$name.regressions.log" 2>&1; then
            tail -n 40 "$build_dir/$name.regressions.log"
            echo "== $name: a past finding fails again (log: $build_dir/$name.regressions.log)"
            status=1
        fi
    fi
    corpus="corpus_$name"
    mkdir -p "$build_dir/$corpus"
    cp -n "tests/fuzz/corpus/$short"/* "$build_dir/$corpus"/ 2>/dev/null || true
    echo "== $name: ${seconds} s on $build_dir/$corpus (seeds from tests/fuzz/corpus/$short)"
    if ! (cd "$build_dir" && "./$name" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
            -print_final_stats=1 "$corpus"); then
        echo "== $name: FAILED (the input is kept in $build_dir)"
        status=1
    fi
done
exit $status
