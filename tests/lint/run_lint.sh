#!/usr/bin/env bash
# Static analysis of control/, hal/ and firmware/: clang-tidy and cppcheck (docs/quality.md,
# "Static analysis"). Any finding of either tool fails the run.
set -euo pipefail

FOLDERS=(control hal firmware)
# The SocketCAN driver is the one file only a native build compiles: its absence from the
# compile database would silently skip it.
REQUIRED=(hal/linux/socketcan_bus.cpp)

usage() {
  cat <<EOF
usage: tests/lint/run_lint.sh [--jobs N] [--only clang-tidy|cppcheck]
       tests/lint/run_lint.sh --help

Configures a compile database with clang++ in build/lint (tests and benchmarks off), then runs
  clang-tidy  (.clang-tidy at the repository root) on every .cpp of ${FOLDERS[*]} in the database,
              with their headers (HeaderFilterRegex), in parallel (run-clang-tidy);
  cppcheck    on the same sources (--project=build/lint/compile_commands.json), with
              --enable=warning,style,performance,portability --std=c++20 --inline-suppr and the
              justified false positives of tests/lint/cppcheck-suppressions.txt.
Prints every finding, then one summary line per tool. Logs: build/lint/clang-tidy.log,
build/lint/cppcheck.log.

  --jobs N    parallel jobs for both tools (default: nproc)
  --only T    run only clang-tidy or only cppcheck

Exit status: 0 no finding, 1 a finding (or a tool failed), 2 bad arguments.
EOF
}

jobs=$(nproc 2>/dev/null || echo 2)
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --jobs|-j)
      [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || { echo "run_lint.sh: --jobs needs a positive integer" >&2; exit 2; }
      jobs=$2; shift 2 ;;
    --only)
      [[ $# -ge 2 && ( $2 == clang-tidy || $2 == cppcheck ) ]] ||
        { echo "run_lint.sh: --only needs clang-tidy or cppcheck" >&2; exit 2; }
      only=$2; shift 2 ;;
    *)
      echo "run_lint.sh: unknown argument '$1'" >&2
      usage >&2
      exit 2 ;;
  esac
done

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"

find_tool() {
  local t
  for t in "$@"; do
    if command -v "$t" >/dev/null; then echo "$t"; return 0; fi
  done
  echo "run_lint.sh: none of $* is installed (./run.sh lint installs them)" >&2
  exit 1
}
run_tidy=$(find_tool run-clang-tidy-14 run-clang-tidy)
tidy=$(find_tool clang-tidy-14 clang-tidy)
cppcheck=$(find_tool cppcheck)
find_tool clang++ >/dev/null

build=build/lint
mkdir -p "$build"
if ! cmake -S . -B "$build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_BUILD_TYPE=Release -DUSV_BUILD_TESTS=OFF -DUSV_BUILD_BENCH=OFF -DUSV_FUZZ=OFF \
      >"$build/configure.log" 2>&1; then
  cat "$build/configure.log"
  echo "run_lint.sh: configuring $build failed" >&2
  exit 1
fi

# The database's sources under the linted folders, relative to the root, sorted.
mapfile -t files < <(python3 - "$build/compile_commands.json" "$root" "${FOLDERS[@]}" <<'EOF'
import json, os, sys
db, root, folders = sys.argv[1], sys.argv[2], sys.argv[3:]
names = set()
for entry in json.load(open(db)):
    path = os.path.relpath(os.path.join(entry["directory"], entry["file"]), root)
    if path.split(os.sep)[0] in folders and path.endswith(".cpp"):
        names.add(path)
print("\n".join(sorted(names)))
EOF
)
if [[ ${#files[@]} -eq 0 ]]; then
  echo "run_lint.sh: no source of ${FOLDERS[*]} in $build/compile_commands.json" >&2
  exit 1
fi
for f in "${REQUIRED[@]}"; do
  printf '%s\n' "${files[@]}" | grep -qx "$f" ||
    { echo "run_lint.sh: $f is not in the compile database (not a native Linux build?)" >&2; exit 1; }
done

status=0
summary=()

if [[ $only != cppcheck ]]; then
  echo "run_lint.sh: clang-tidy on ${#files[@]} files, $jobs jobs"
  # Anchored regexes of the selected sources (run-clang-tidy matches them against absolute paths).
  regexes=()
  for f in "${files[@]}"; do regexes+=("^${root//./\\.}/${f//./\\.}\$"); done
  tidy_rc=0
  nice -n 10 "$run_tidy" -clang-tidy-binary "$(command -v "$tidy")" -p "$build" -j "$jobs" -quiet \
    "${regexes[@]}" 2>&1 | sed -E 's/\x1b\[[0-9;]*m//g' >"$build/clang-tidy.log" || tidy_rc=$?
  # One line per distinct finding: a header's finding is reported by every source including it.
  grep -E '^[^ ].*:[0-9]+:[0-9]+: (warning|error): .*\[[a-zA-Z0-9.,-]+\]$' "$build/clang-tidy.log" |
    sed "s|^$root/||" | sort -u >"$build/clang-tidy-findings.txt" || true
  tidy_findings=$(wc -l <"$build/clang-tidy-findings.txt")
  cat "$build/clang-tidy-findings.txt"
  if [[ $tidy_findings -eq 0 && $tidy_rc -ne 0 ]]; then
    tail -n 40 "$build/clang-tidy.log"
    echo "run_lint.sh: run-clang-tidy failed (exit status $tidy_rc) without a parsable finding" >&2
    tidy_findings=1
  fi
  [[ $tidy_findings -eq 0 ]] || status=1
  summary+=("clang-tidy: ${#files[@]} files checked, $tidy_findings findings")
fi

if [[ $only != clang-tidy ]]; then
  echo "run_lint.sh: cppcheck on ${#files[@]} files, $jobs jobs"
  filters=()
  for d in "${FOLDERS[@]}"; do filters+=("--file-filter=$d/*"); done
  cpp_rc=0
  nice -n 10 "$cppcheck" --project="$build/compile_commands.json" "${filters[@]}" \
    --enable=warning,style,performance,portability --std=c++20 --inline-suppr --error-exitcode=1 \
    --suppressions-list=tests/lint/cppcheck-suppressions.txt \
    --suppress='*:/usr/*' -i /usr/include -i "$build" \
    --template='{file}:{line}:{column}: {severity}: {message} [{id}]' -q -j "$jobs" \
    >"$build/cppcheck.log" 2>&1 || cpp_rc=$?
  grep -E '^[^ ].*:[0-9]+:[0-9]+: [a-z]+: .*\[[a-zA-Z0-9_]+\]$' "$build/cppcheck.log" |
    sed "s|^$root/||" | sort -u >"$build/cppcheck-findings.txt" || true
  cpp_findings=$(wc -l <"$build/cppcheck-findings.txt")
  cat "$build/cppcheck-findings.txt"
  if [[ $cpp_findings -eq 0 && $cpp_rc -ne 0 ]]; then
    cat "$build/cppcheck.log"
    echo "run_lint.sh: cppcheck failed (exit status $cpp_rc) without a parsable finding" >&2
    cpp_findings=1
  fi
  [[ $cpp_findings -eq 0 ]] || status=1
  summary+=("cppcheck: ${#files[@]} files checked, $cpp_findings findings")
fi

printf '%s\n' "${summary[@]}"
exit $status
