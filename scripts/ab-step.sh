#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# In-process A/B timing of two revisions: the benchmark's MHD flow (benchmarks/common/fixture.hpp, from the working
# tree) built against each revision's include/ tree into one binary (benchmarks/ab/: the two copies in different
# namespaces), one step of each in turn, the wall time of one phase per step and the median ratio B/A.  Both copies
# share the host's noise, so ratios of a few per cent are measurable where separate runs are not (an identical pair
# gives 0.98-1.02; a loaded host can still mislead).
# Usage: scripts/ab-step.sh REV_A REV_B [NX] [STEPS] [PHASE] [LAYOUT]
#   REV_A, REV_B  git revisions (commit, branch, HEAD~1) or WORKTREE for the working tree's include/
#   NX 64, STEPS 12, PHASE step (or neighbours, density, force, update), LAYOUT uniform (or clustered: 1000:1)
# Environment: CXX (default g++), FLAGS (default the benchmarks' "-O3 -march=native -fno-math-errno
#   -mprefer-vector-width=512"), CXX_B and FLAGS_B (side B's compiler, default CXX, and flags added to its FLAGS, to
#   compare compilers or flags: e.g. CXX_B=clang++-14 with REV_B = REV_A; a Clang side links LLVM's OpenMP runtime
#   beside GCC's), OMP_NUM_THREADS (default 1), GLIBC_TUNABLES (default
#   glibc.malloc.mmap_threshold=33554432: the columns of both sides from the heap.  With glibc's default the side
#   built first got its columns from mmap, each at the same offset in a page, and the other from the heap, after the
#   first's frees had raised the threshold: an identical pair gave 0.953 at 64^3, 1.003 with this setting).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [ $# -lt 2 ]; then
    sed -n '3,17p' "$0" >&2
    exit 2
fi
rev_a="$1" rev_b="$2" nx="${3:-64}" steps="${4:-12}" phase="${5:-step}" layout="${6:-uniform}"
cxx="${CXX:-g++}"
cxx_b="${CXX_B:-$cxx}"
read -ra flags <<< "${FLAGS:--O3 -march=native -fno-math-errno -mprefer-vector-width=512}"
read -ra flags_b <<< "${FLAGS_B:-}"
link_omp=()  # a Clang side's OpenMP runtime (libomp), beside GCC's libgomp
for c in "$cxx" "$cxx_b"; do
    if "$c" --version 2>/dev/null | grep -qi clang; then
        llvm_lib="$(dirname "$(readlink -f "$(command -v "$c")")")/../lib"  # (e.g. /usr/lib/llvm-14/lib)
        link_omp=(-L"$llvm_lib" -lomp -Wl,-rpath,"$llvm_lib")
    fi
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

tree() {  # tree REV DIR: REV's include/ in DIR/include
    mkdir -p "$2"
    if [ "$1" = WORKTREE ]; then cp -r include "$2/"; else git archive "$1" include | tar -x -C "$2"; fi
}
tree "$rev_a" "$work/a"
tree "$rev_b" "$work/b"
common=(-std=c++20 "${flags[@]}" -fopenmp -DNDEBUG -DEIGEN_DONT_VECTORIZE -Ibenchmarks -isystem /usr/include/eigen3
        -Wall -Wextra -Wpedantic)
"$cxx" "${common[@]}" -Dspmhd=spmhd_a -Dbench=bench_a -DAB_SIDE=ab_a -I"$work/a/include" \
    -c benchmarks/ab/ab_side.cpp -o "$work/a.o" &
side_a=$!
"$cxx_b" "${common[@]}" "${flags_b[@]}" -Dspmhd=spmhd_b -Dbench=bench_b -DAB_SIDE=ab_b -I"$work/b/include" \
    -c benchmarks/ab/ab_side.cpp -o "$work/b.o" &
side_b=$!
wait "$side_a"
wait "$side_b"
"$cxx" "${common[@]}" benchmarks/ab/ab_main.cpp "$work/a.o" "$work/b.o" -o "$work/ab" -lbenchmark -lpthread \
    "${link_omp[@]}"
echo "A = $rev_a ($cxx ${flags[*]}), B = $rev_b ($cxx_b ${flags[*]} ${flags_b[*]}), OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}"
OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" GLIBC_TUNABLES="${GLIBC_TUNABLES:-glibc.malloc.mmap_threshold=33554432}" \
    "$work/ab" "$nx" "$steps" "$phase" "$layout"
