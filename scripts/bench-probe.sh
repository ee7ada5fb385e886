#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Time the hydro benchmarks against the probe yardstick (../shared/probe/pairkernel.cpp) in one command and
# print each benchmark's ns/particle and its ratio to the probe's ns/particle ("probe units").
#
# The probe runs with OMP_NUM_THREADS=1 (its ns/particle at interior-mean neighbours is one probe unit), once
# before and once after the benchmarks; the ratios use the mean of the two, and the spread shows drift.
# The benchmark binary runs once per entry of THREADS; with several entries the speed-up over the first is
# printed too.  Wall-clock ratios are the headline; with one thread a CPU-time ratio is printed as well (CPU
# time is robust to time-slicing by other jobs on a shared machine; with more threads the benchmark's CPU time
# covers only the main thread, so it is not shown).
#
# Environment: BUILD_DIR (default build-bench; a new one is configured with the benchmarks only, an existing one
#   keeps its tests and examples), SPMHD_PROBE_DIR (default ../shared/probe from the repository
#   root), THREADS (default "1"; e.g. "1 2"), REPS (default 5), MIN_TIME (default 0.2, seconds),
#   BENCHES (default "bench_step bench_density bench_force bench_neighbours"), FILTER (default '/64/'),
#   CXX (compiler for the benchmarks; the probe always uses g++).
# Arguments go to every benchmark binary.  Needs cmake, g++ and python3.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${BUILD_DIR:-build-bench}"
probe_dir="${SPMHD_PROBE_DIR:-../shared/probe}"
read -ra threads <<< "${THREADS:-1}"
reps="${REPS:-5}"
min_time="${MIN_TIME:-0.2}"
filter="${FILTER:-/64/}"
read -ra benches <<< "${BENCHES:-bench_step bench_density bench_force bench_neighbours}"

if [ ! -f "$probe_dir/pairkernel.cpp" ]; then
    echo "bench-probe: $probe_dir/pairkernel.cpp not found (set SPMHD_PROBE_DIR)" >&2
    exit 1
fi

configure=(cmake -S . -B "$build_dir" -DSPMHD_BUILD_BENCHMARKS=ON)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then  # a new build: benchmarks only (an existing one keeps its tests)
    configure+=(-DSPMHD_BUILD_TESTS=OFF -DSPMHD_BUILD_EXAMPLES=OFF)
fi
if [ -n "${CXX:-}" ]; then
    configure+=("-DCMAKE_CXX_COMPILER=$CXX")
fi
"${configure[@]}" >/dev/null
cmake --build "$build_dir" --target "${benches[@]}" -j "$(nproc)" >/dev/null
mkdir -p "$build_dir/probe"
g++ -O3 -march=native -fno-math-errno -fopenmp "$probe_dir/pairkernel.cpp" -o "$build_dir/probe/pairkernel"

out="$build_dir/bench-probe"
mkdir -p "$out"
rm -f "$out"/*.json "$out"/probe_*.txt

run_probe() {
    OMP_NUM_THREADS=1 "$build_dir/probe/pairkernel" 40 1.2 7 | tee "$out/probe_$1.txt"
}

echo "== probe (before)"
run_probe before
for t in "${threads[@]}"; do
    for b in "${benches[@]}"; do
        echo "== $b, OMP_NUM_THREADS=$t"
        OMP_NUM_THREADS="$t" "$build_dir/benchmarks/$b" \
            --benchmark_filter="$filter" --benchmark_repetitions="$reps" --benchmark_min_time="$min_time" \
            --benchmark_display_aggregates_only=true \
            --benchmark_out="$out/${b}_t$t.json" --benchmark_out_format=json "$@"
    done
done
echo "== probe (after)"
run_probe after

python3 - "$out" "${threads[@]}" <<'EOF'
import glob, json, re, statistics, sys

out, threads = sys.argv[1], sys.argv[2:]

def probe(tag):
    text = open(f"{out}/probe_{tag}.txt").read()
    wall = re.search(r"force loop: median.*interior-mean neighbours: ([0-9.]+) ns", text)
    cpu = re.search(r"CPU-time based.*?; ([0-9.]+) ns/particle at interior-mean", text)
    if not wall or not cpu:
        sys.exit(f"bench-probe: cannot read the probe's output in {out}/probe_{tag}.txt")
    return float(wall.group(1)), float(cpu.group(1))

(pw0, pc0), (pw1, pc1) = probe("before"), probe("after")
pw, pc = (pw0 + pw1) / 2, (pc0 + pc1) / 2
print(f"\nprobe unit (1 thread, interior-mean neighbours): wall {pw:.1f} ns/particle "
      f"(before {pw0:.1f}, after {pw1:.1f}); CPU {pc:.1f} ns/particle (before {pc0:.1f}, after {pc1:.1f})")

def load(t):
    runs = {}
    for path in sorted(glob.glob(f"{out}/*_t{t}.json")):
      for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") != "iteration" or "t_per_particle" not in b:
            continue
        r = runs.setdefault(b["run_name"].removesuffix("/real_time"),
                            {"wall": [], "cpu": [], "pair": [], "nb": [], "gflops": []})
        r["wall"].append(b["t_per_particle"] * 1e9)
        r["cpu"].append(b["t_per_particle"] * 1e9 * b["cpu_time"] / b["real_time"])
        r["pair"].append(b["t_per_pair"] * 1e9)
        r["nb"].append(b["neighbours"])
        r["gflops"].append(b.get("gflops", 0.0))
    return runs

results = {t: load(t) for t in threads}
med = statistics.median
for t in threads:
    print(f"\nOMP_NUM_THREADS={t}: medians of {len(next(iter(results[t].values()))['wall'])} repetitions "
          f"(wall clock; [min, max] of ns/particle)")
    head = f"{'benchmark':<28}{'ns/particle':>12}{'[min, max]':>20}{'ns/pair':>10}{'neighbours':>12}{'GFLOP/s':>9}{'probe units':>13}"
    if t == "1":
        head += f"{'CPU ns/part':>13}{'CPU units':>11}"
    if t != threads[0]:
        head += f"{'speed-up':>10}"
    print(head)
    for name, r in results[t].items():
        w = med(r["wall"])
        line = (f"{name:<28}{w:>12.1f}{'[%.1f, %.1f]' % (min(r['wall']), max(r['wall'])):>20}"
                f"{med(r['pair']):>10.2f}{med(r['nb']):>12.2f}{med(r['gflops']):>9.2f}{w / pw:>13.3f}")
        if t == "1":
            c = med(r["cpu"])
            line += f"{c:>13.1f}{c / pc:>11.3f}"
        if t != threads[0] and name in results[threads[0]]:
            line += f"{med(results[threads[0]][name]['wall']) / w:>10.2f}"
        print(line)
EOF
