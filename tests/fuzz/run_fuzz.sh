#!/usr/bin/env bash
# Runs a libFuzzer target of tests/fuzz for a bounded time (docs/quality.md, "Fuzzing").
set -euo pipefail

TARGETS=(fuzz_can_decoders fuzz_reassembler fuzz_config_parser fuzz_scenario_parser fuzz_qp_reader fuzz_qp_solver
         fuzz_link_receiver)

usage() {
  cat <<EOF
usage: tests/fuzz/run_fuzz.sh TARGET SECONDS
       tests/fuzz/run_fuzz.sh --help

Builds the \`fuzz\` preset if needed (cmake --preset fuzz && cmake --build --preset fuzz -j1),
then fuzzes TARGET for SECONDS from a temporary copy of tests/fuzz/corpus/TARGET/ (the
checked-in corpus is not changed), with -timeout=10 -rss_limit_mb=2048 and the dictionary
tests/fuzz/dict/TARGET.dict when there is one. Prints the executions per second and the total
executions (libFuzzer's -print_final_stats=1). Any crash, leak, timeout or out-of-memory input is
saved under tests/fuzz/crashes/ (with the fuzzer's log beside it) and the script exits 1.

TARGET is one of: ${TARGETS[*]}
or \`all\`: each target in turn, SECONDS each (exit 1 if any of them found something).
EOF
}

if [[ $# -ge 1 && ( $1 == --help || $1 == -h ) ]]; then
  usage
  exit 0
fi
if [[ $# -ne 2 ]]; then
  echo "run_fuzz.sh: expected TARGET SECONDS" >&2
  usage >&2
  exit 2
fi
target=$1
seconds=$2
if ! [[ $seconds =~ ^[1-9][0-9]*$ ]]; then
  echo "run_fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2
  exit 2
fi
if [[ $target == all ]]; then
  selected=("${TARGETS[@]}")
else
  found=0
  for t in "${TARGETS[@]}"; do [[ $t == "$target" ]] && found=1; done
  if [[ $found -eq 0 ]]; then
    echo "run_fuzz.sh: unknown target '$target' (one of: ${TARGETS[*]}, all)" >&2
    exit 2
  fi
  selected=("$target")
fi

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
if [[ ! -f build/fuzz/CMakeCache.txt ]]; then
  cmake --preset fuzz
fi
cmake --build --preset fuzz -j1

crashes=tests/fuzz/crashes
mkdir -p "$crashes"

# run_one TARGET: fuzz it; prints the figures, saves findings; returns the fuzzer's exit status.
run_one() {
  local t=$1
  local work
  work=$(mktemp -d "${TMPDIR:-/tmp}/usv-$t.XXXXXX")
  mkdir -p "$work/corpus" "$work/artifacts"
  cp -R "tests/fuzz/corpus/$t/." "$work/corpus/"
  local args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
              -artifact_prefix="$work/artifacts/")
  if [[ -f tests/fuzz/dict/$t.dict ]]; then
    args+=(-dict="tests/fuzz/dict/$t.dict")
  fi
  echo "== $t: ${seconds} s: build/fuzz/bin/$t ${args[*]} <copy of tests/fuzz/corpus/$t>"
  local rc=0
  "build/fuzz/bin/$t" "${args[@]}" "$work/corpus" >"$work/log" 2>&1 || rc=$?

  local execs eps
  execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$work/log" | tail -n 1)
  eps=$(sed -n 's/^stat::average_exec_per_sec: *\([0-9]*\).*/\1/p' "$work/log" | tail -n 1)
  local corpus_files
  corpus_files=$(find "$work/corpus" -type f | wc -l)
  echo "$t: total executions ${execs:-?}, executions/s ${eps:-?}, corpus $(ls "tests/fuzz/corpus/$t" | wc -l) -> ${corpus_files} inputs, exit status $rc"

  local saved=0
  for f in "$work"/artifacts/*; do
    [[ -e $f ]] || continue
    local dest
    dest="$crashes/$t-$(basename "$f")"
    cp "$f" "$dest"
    cp "$work/log" "$dest.log"
    echo "$t: saved $dest (log: $dest.log)"
    saved=1
  done
  if [[ $rc -ne 0 ]]; then
    echo "---- last lines of the fuzzer's output ----"
    tail -n 60 "$work/log"
    if [[ $saved -eq 0 ]]; then
      cp "$work/log" "$crashes/$t-failure.log"
      echo "$t: no input saved; log in $crashes/$t-failure.log"
    fi
  fi
  rm -rf "$work"
  return $rc
}

status=0
for t in "${selected[@]}"; do
  run_one "$t" || status=1
done
exit $status
