#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Which pair loops the compiler vectorises: compiles benchmarks/bench_step.cpp (the default 3D MHD solver and the
# hydro solver) with the benchmark flags and GCC's -fopt-info-vec, and prints the vectorised loops of the density
# pass (hydro/density.hpp) and the force loop (hydro/forces.hpp) with their source lines.
# Environment: CXX (default g++; GCC's report format), FLAGS (default "-O3 -march=native -fno-math-errno -mprefer-vector-width=512", as cmake/SpmhdNativeFlags.cmake).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

cxx="${CXX:-g++}"
read -ra flags <<< "${FLAGS:--O3 -march=native -fno-math-errno -mprefer-vector-width=512}"
report=$(mktemp)
trap 'rm -f "$report"' EXIT
"$cxx" -std=c++20 "${flags[@]}" -fopenmp -DNDEBUG -DEIGEN_DONT_VECTORIZE -Iinclude -Ibenchmarks \
    -I/usr/include/eigen3 -c benchmarks/bench_step.cpp -o /dev/null -fopt-info-vec-optimized 2> "$report" || {
    cat "$report" >&2
    exit 1
}
for header in hydro/density.hpp hydro/forces.hpp; do
    echo "== $header"
    grep -E "spmhd/$header:[0-9]+:[0-9]+: optimized: loop vectorized" "$report" | sed -E 's|.*spmhd/||' |
        sort -t: -k2,2n -u | while IFS=: read -r file line col rest; do
        printf '%-22s line %-4s %s\n' "$file" "$line" "${rest# optimized: }"
        sed -n "$((line + 1))p" "include/spmhd/$file" | sed 's/^ */        /'
    done
done
