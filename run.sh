#!/usr/bin/env bash
# One entry point for users and CI. See README.md.
#   ./run.sh demo   install what is missing, build, run the article's three cases: tables and plots
#   ./run.sh test   install what is missing, build, run the whole test suite (release and asan)
#   ./run.sh build PRESET   configure and build one preset (debug, release, asan)
set -euo pipefail
cd "$(dirname "$0")"

BUILD_PACKAGES=(cmake make g++ libeigen3-dev libgtest-dev libbenchmark-dev)
DEMO_PACKAGES=(python3-matplotlib)
JOBS="$(nproc 2>/dev/null || echo 2)"

usage() {
  sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'
}

# Installs the Debian packages of the arguments that are not installed yet (apt-get update first).
ensure_packages() {
  local missing=()
  local pkg
  for pkg in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  echo "run.sh: installing missing packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
}

build_preset() {
  local preset="$1"
  echo "run.sh: configuring and building preset '$preset'"
  cmake --preset "$preset" >"build-$preset.log" 2>&1 || { cat "build-$preset.log"; exit 1; }
  cmake --build --preset "$preset" -j"$JOBS" >>"build-$preset.log" 2>&1 || { tail -n 60 "build-$preset.log"; exit 1; }
  mkdir -p build && mv -f "build-$preset.log" "build/$preset.log"
}

cmd="${1:-}"
case "$cmd" in
  demo)
    ensure_packages "${BUILD_PACKAGES[@]}" "${DEMO_PACKAGES[@]}"
    build_preset release
    build/release/bin/usv-sim paper --out results
    echo
    cat results/tables.md
    ;;
  test)
    ensure_packages "${BUILD_PACKAGES[@]}" "${DEMO_PACKAGES[@]}"
    build_preset release
    ctest --preset release -j"$JOBS"
    build_preset asan
    ctest --preset asan -j"$JOBS"
    ;;
  build)
    [ $# -ge 2 ] || { echo "run.sh: build needs a preset (debug, release, asan)" >&2; usage >&2; exit 2; }
    ensure_packages "${BUILD_PACKAGES[@]}"
    build_preset "$2"
    ;;
  -h|--help|help)
    usage
    ;;
  *)
    if [ -z "$cmd" ]; then echo "run.sh: missing command" >&2; else echo "run.sh: unknown command '$cmd'" >&2; fi
    usage >&2
    exit 2
    ;;
esac
