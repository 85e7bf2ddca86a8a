#!/usr/bin/env bash
# ./run.sh bench (docs/benchmarks.md): builds usv-bench, usv-bench-driver and usv-fw in the
# release preset (only those targets), then
#   1. usv-bench, 5 repetitions, JSON              -> results/bench/usv-bench.json
#      and the formation step pinned to each CPU    -> results/bench/formation_cpu<i>.json
#   2. usv-fw --bench-loop at 0.1 s and at 0.01 s  -> results/bench/loop_*.json
#   3. callgrind instruction counts (MPC step, formation step, firmware cycle)
#   4. stack high-water and heap after start-up    -> results/bench/memory.json
#   5. size of usv-fw                              -> results/bench/size.txt
# and writes results/bench.json with a summary on stdout. Environment: BENCH_BUILD_DIR (default
# build/release), BENCH_QUICK=1 (short runs, a smoke test; the figures are then not for docs).
set -euo pipefail
cd "$(dirname "$0")/../.."

BUILD_DIR="${BENCH_BUILD_DIR:-build/release}"
OUT=results/bench
QUICK="${BENCH_QUICK:-0}"
JOBS="$(nproc 2>/dev/null || echo 2)"
mkdir -p "$OUT"

echo "run.sh bench: building usv-bench usv-bench-driver usv-fw in $BUILD_DIR"
cmake --preset release -B "$BUILD_DIR" >"$OUT/build.log" 2>&1 || { cat "$OUT/build.log"; exit 1; }
cmake --build "$BUILD_DIR" -j"$JOBS" --target usv-bench usv-bench-driver usv-fw >>"$OUT/build.log" 2>&1 ||
  { tail -n 60 "$OUT/build.log"; exit 1; }
BIN="$BUILD_DIR/bin"

if [ "$QUICK" = 1 ]; then
  REPS=2; MIN_TIME=0.05; LOOP_SLOW=2; LOOP_FAST=2
else
  REPS=5; MIN_TIME=0.5; LOOP_SLOW=60; LOOP_FAST=30
fi

echo "run.sh bench: usv-bench ($REPS repetitions)"
"$BIN/usv-bench" --benchmark_repetitions="$REPS" --benchmark_min_time="$MIN_TIME" \
  --benchmark_display_aggregates_only=true --benchmark_out="$OUT/usv-bench.json" --benchmark_out_format=json \
  >"$OUT/usv-bench.txt"

# The formation step again, pinned to each CPU in turn: on a shared host the vCPUs can run the
# same instructions at different speeds (docs/benchmarks.md); this says how far apart they were
# during this run. The acceptance figures stay those of the unpinned run above.
for cpu in $(seq 0 $((JOBS - 1))); do
  echo "run.sh bench: formation step pinned to CPU $cpu"
  taskset -c "$cpu" "$BIN/usv-bench" --benchmark_filter='^BM_Formation_NmpcStep' --benchmark_repetitions=3 \
    --benchmark_min_time="$MIN_TIME" --benchmark_out="$OUT/formation_cpu$cpu.json" --benchmark_out_format=json \
    >/dev/null
done

echo "run.sh bench: usv-fw --bench-loop (${LOOP_SLOW} s at 0.1 s, ${LOOP_FAST} s at 0.01 s)"
"$BIN/usv-fw" --bench-loop --period 0.1 --seconds "$LOOP_SLOW" --json >"$OUT/loop_0.1.json"
"$BIN/usv-fw" --bench-loop --period 0.01 --seconds "$LOOP_FAST" --json >"$OUT/loop_0.01.json"

echo "run.sh bench: instruction counts (valgrind --tool=callgrind)"
for what in mpc formation firmware fleet2 fleet8 sep0 sep2 sep8 vessel; do
  valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no \
    --callgrind-out-file="$OUT/callgrind_$what.out" "$BIN/usv-bench-driver" instructions --what "$what" \
    >"$OUT/callgrind_$what.json" 2>"$OUT/callgrind_$what.log"
done

echo "run.sh bench: stack and heap"
"$BIN/usv-bench-driver" memory >"$OUT/memory.json"
size "$BIN/usv-fw" >"$OUT/size.txt"

MACHINE="$(lscpu | sed -n 's/^Model name: *//p' | head -n1), $(nproc) CPUs, $(uname -sr)"
python3 tests/bench/bench_summary.py "$OUT" "$MACHINE"
