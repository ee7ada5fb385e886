#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build the libFuzzer harnesses with clang (address + undefined sanitizers) and run each for a bounded time on a copy
# of its corpus.  Environment: BUILD_DIR (default build-fuzz), FUZZ_SECONDS (default 60).  Exit status: 0 when no
# harness found a crash, hang or leak; otherwise 1, with the input kept in BUILD_DIR as crash-*, timeout-*, leak-*.
# Needs clang and libhdf5-dev.  Not yet in .ci/run: the snapshot reader's harness finds a heap-buffer-overflow inside
# libhdf5 1.10.8 (H5Aiterate2 on a corrupted attribute message) within seconds; see tests/fuzz/README.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${BUILD_DIR:-build-fuzz}"
seconds="${FUZZ_SECONDS:-60}"
mkdir -p "$build_dir"
hdf5_inc=/usr/include/hdf5/serial
hdf5_lib=/usr/lib/x86_64-linux-gnu/hdf5/serial
status=0
for harness in tests/fuzz/fuzz_*.cpp; do
    name="$(basename "$harness" .cpp)"
    corpus_src="tests/fuzz/corpus/${name#fuzz_}"
    corpus_src="${corpus_src%_reader}"
    clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fopenmp \
        -I include -I /usr/include/eigen3 -I "$hdf5_inc" "$harness" -L "$hdf5_lib" -lhdf5 -o "$build_dir/$name"
    corpus="$build_dir/corpus_$name"
    mkdir -p "$corpus"
    cp -n "$corpus_src"/* "$corpus"/ 2>/dev/null || true
    echo "== $name: ${seconds} s on $corpus (seeds from $corpus_src)"
    if ! (cd "$build_dir" && "./$name" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
            "corpus_$name"); then
        status=1
    fi
done
exit $status
