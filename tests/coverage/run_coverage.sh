#!/usr/bin/env bash
# Line and branch coverage (gcov + gcovr) of control/, hal/ and firmware/ (docs/quality.md, "Coverage").
set -euo pipefail

MIN_LINES=90
MIN_BRANCHES=75

usage() {
  cat <<EOF2
usage: tests/coverage/run_coverage.sh [--no-build] [--jobs N]
       tests/coverage/run_coverage.sh --help

Builds the \`coverage\` preset (gcc, --coverage -O0 -g -DNDEBUG -fno-exceptions) unless
--no-build, deletes the counters of any earlier run (*.gcda), runs every native test (ctest
--preset coverage -LE hil -jN; the hil tests need the qemu virtual machine and are left out),
then gcovr over control/,
hal/ and firmware/ (tests/, sim_host/ and /usr excluded; unreachable and exception-only branches
excluded, see docs/quality.md) and writes

  results/coverage/index.html         detailed HTML report, one page per source file
  results/coverage/coverage.json      gcovr's JSON (every line and branch)
  results/coverage/summary.json       gcovr's JSON summary (per file)
  results/coverage/summary.txt        the per-folder table printed at the end, weakest files

Prints lines and branches for control/, hal/can/, the rest of hal/ (core, linux, sim) and
firmware/. Exit status 1 unless control/ and hal/can/ each reach >= ${MIN_LINES} % of lines and
>= ${MIN_BRANCHES} % of branches (also when a test fails: the figures are printed anyway);
2 on a usage error. --jobs N: ctest's parallel jobs (default 2).
EOF2
}

build=1
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --no-build) build=0; shift ;;
    --jobs)
      [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || { echo "run_coverage.sh: --jobs needs a positive integer" >&2; exit 2; }
      jobs=$2; shift 2 ;;
    *) echo "run_coverage.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
bdir=build/coverage
out=results/coverage

for tool in gcovr gcov python3; do
  command -v "$tool" >/dev/null || { echo "run_coverage.sh: '$tool' not found (./run.sh coverage installs gcovr)" >&2; exit 2; }
done

if [[ $build -eq 1 ]]; then
  [[ -f $bdir/CMakeCache.txt ]] || cmake --preset coverage
  cmake --build --preset coverage -j"$jobs"
fi
[[ -f $bdir/CMakeCache.txt ]] || { echo "run_coverage.sh: $bdir is not configured (drop --no-build)" >&2; exit 2; }

# Counters of an earlier run would add up with this one.
find "$bdir" -name '*.gcda' -delete

tests_ok=1
ctest --preset coverage -LE hil -j"$jobs" || tests_ok=0

rm -rf "$out"
mkdir -p "$out"
# --gcov-executable: the gcov of the compiler that built the tree (gcc 12 on Debian 12).
gcovr --root "$root" --object-directory "$bdir" \
      --filter '(.+/)?control/' --filter '(.+/)?hal/' --filter '(.+/)?firmware/' \
      --exclude '(.+/)?tests/' --exclude '(.+/)?sim_host/' --exclude '/usr/' --exclude '(.+/)?build/' \
      --exclude-unreachable-branches --exclude-throw-branches \
      --gcov-executable gcov -j "$jobs" \
      --html-details "$out/index.html" --html-title "usv-formation coverage: control/, hal/, firmware/" \
      --json "$out/coverage.json" --json-summary-pretty --json-summary "$out/summary.json" \
      >"$out/gcovr.log" 2>&1 || { cat "$out/gcovr.log" >&2; echo "run_coverage.sh: gcovr failed" >&2; exit 1; }

status=0
python3 tests/coverage/coverage_summary.py "$out/summary.json" --min-lines "$MIN_LINES" \
        --min-branches "$MIN_BRANCHES" --text "$out/summary.txt" || status=1
echo "run_coverage.sh: report $out/index.html, summary $out/summary.txt"
if [[ $tests_ok -eq 0 ]]; then
  echo "run_coverage.sh: some tests failed (see ctest's output above)" >&2
  status=1
fi
exit "$status"
