#!/usr/bin/env bash
# One entry point for users and CI. See README.md.
#   ./run.sh demo   install what is missing, build, run the article's three cases: tables and plots
#   ./run.sh test   install what is missing, build, run the test suite (release with the HIL VM, asan with
#                   the fuzz runs; CI)
#   ./run.sh test-aarch64  the aarch64 unit tests under qemu, compared with release (CI, after `test`)
#   ./run.sh test-cross  aarch64 and armhf cross builds, their tests under qemu user emulation
#   ./run.sh fuzz TARGET SECONDS  libFuzzer run of one target (or all) from its corpus (docs/quality.md)
#   ./run.sh tsan   ThreadSanitizer build and run of the threaded parts (the sweep)
#   ./run.sh lint   clang-tidy and cppcheck on control/, hal/, firmware/: zero findings or exit 1
#   ./run.sh coverage  line and branch coverage of the native tests (gcovr): results/coverage/, thresholds
#   ./run.sh test-hil    only the hardware-in-the-loop tests on SocketCAN in a qemu VM (docs/hil.md)
#   ./run.sh build PRESET   configure and build one preset (debug, release, asan, aarch64, armhf)
#   ./run.sh build-aarch64  cross-build a stripped usv-fw for 64-bit ARM: build/aarch64/bin/usv-fw
#   ./run.sh bench  build the benchmarks (release), time, count instructions: results/bench.json
set -euo pipefail
cd "$(dirname "$0")"

BUILD_PACKAGES=(cmake make g++ libeigen3-dev libgtest-dev libbenchmark-dev libsodium-dev)
DEMO_PACKAGES=(python3-matplotlib)
# The asan preset and the fuzz targets are built by Clang (libFuzzer, and half GCC's compile time).
SANITIZER_PACKAGES=(clang libclang-rt-14-dev)
# aarch64 (in `test-aarch64` and `test-cross`) and armhf (in `test-cross` only). libsodium for the targets comes from Debian
# multiarch (ensure_cross_sodium); its static archive is linked, so the cross sysroot stays the
# only C library of the tests (docs/cross.md, "libsodium: one C library per target").
AARCH64_PACKAGES=(g++-aarch64-linux-gnu qemu-user googletest)
CROSS_PACKAGES=("${AARCH64_PACKAGES[@]}" g++-arm-linux-gnueabihf)
HIL_PACKAGES=(qemu-system-x86 busybox-static cpio can-utils iproute2 xz-utils)
JOBS="$(nproc 2>/dev/null || echo 2)"

usage() {
  sed -n '2,/^set /{/^#/p}' "$0" | sed 's/^# \{0,1\}//'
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

# ensure_cross_sodium DEBIAN_ARCH...: libsodium-dev:<arch> (arm64, armhf) through Debian multiarch;
# adds the architecture to dpkg first (ensure_packages then runs apt-get update, as the package is
# missing). It also brings the multiarch libc6:<arch> into /lib/<triple>: the toolchain files make
# qemu use the cross sysroot's libc all the same (toolchain/linux-gnu-cross.cmake).
ensure_cross_sodium() {
  local arch sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    sudo=(sudo)
  fi
  local packages=()
  for arch in "$@"; do
    if [ "$(dpkg --print-architecture)" != "$arch" ] && ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
      echo "run.sh: adding the dpkg architecture $arch (multiarch libsodium-dev:$arch)"
      "${sudo[@]}" dpkg --add-architecture "$arch"
    fi
    packages+=("libsodium-dev:$arch")
  done
  ensure_packages "${packages[@]}"
}

# build_preset CONFIGURE_PRESET [BUILD_PRESET]: the build preset defaults to the configure preset.
build_preset() {
  local preset="$1"
  local build="${2:-$1}"
  echo "run.sh: configuring and building preset '$build'"
  mkdir -p build
  cmake --preset "$preset" >"build/$preset.log" 2>&1 || { cat "build/$preset.log"; return 1; }
  local start=$SECONDS
  cmake --build --preset "$build" -j"$JOBS" >>"build/$preset.log" 2>&1 || { tail -n 60 "build/$preset.log"; return 1; }
  echo "run.sh: preset '$build' built in $((SECONDS - start)) s"
}

# The stages of `test`: each one's result is kept for the summary, and the suite goes on.
STAGES=()
FAILED=0
run_stage() {  # run_stage NAME COMMAND...: the command's output is shown and kept for the summary
  local name=$1 status=0 log start=$SECONDS
  shift
  log=$(mktemp)
  echo "run.sh: stage '$name': $*"
  "$@" 2>&1 | tee "$log" || status=${PIPESTATUS[0]}
  local counts
  counts=$(grep -E '^[0-9]+% tests passed' "$log" | tail -n 1)
  rm -f "$log"
  local took="$((SECONDS - start)) s"
  if [ "$status" -eq 0 ]; then
    STAGES+=("passed   $name${counts:+ ($counts)}, $took")
  else
    STAGES+=("FAILED   $name${counts:+ ($counts)}, $took")
    FAILED=1
  fi
}
skip_stage() {  # skip_stage NAME WHY
  STAGES+=("NOT RUN  $1 ($2)")
  FAILED=1
}
print_summary() {
  echo
  echo "run.sh test: summary (${SECONDS} s in all)"
  printf '  %s\n' "${STAGES[@]}"
  if [ "$FAILED" -ne 0 ]; then
    echo "run.sh: the suite FAILED" >&2
    exit 1
  fi
  echo "run.sh: the whole suite passed"
}

# The HIL virtual machine's packages (qemu, the initramfs tools) and node for the decoder. When
# they cannot be installed the hil tests report SKIPPED (qemu) or fail (the decoder).
ensure_hil_packages() {
  ensure_packages "${HIL_PACKAGES[@]}" ||
    echo "run.sh: the HIL packages could not be installed: the hil tests will be skipped"
  command -v npm >/dev/null || ensure_packages nodejs npm ||
    echo "run.sh: node and npm could not be installed: the hil_canboat test will fail"
}

# The pinned canboatjs, by npm from the vendored offline cache (tests/hil/install_decoder.sh).
install_decoder() {
  tests/hil/install_decoder.sh ||
    echo "run.sh: the canboatjs decoder could not be installed: the hil_canboat test will fail"
}

cmd="${1:-}"
case "$cmd" in
  demo)
    ensure_packages "${BUILD_PACKAGES[@]}" "${DEMO_PACKAGES[@]}"
    build_preset release
    build/release/bin/usv-sim paper --out results
    # The article's future work: case 1's formation against the fleet link's delay and loss.
    build/release/bin/usv-sim link-sweep --case 1 --out results/link_sweep
    echo
    cat results/tables.md
    ;;
  test)
    # The suite: release, the programs as shipped with the integration tests and the HIL virtual
    # machine (label hil: docs/hil.md), and asan, every test (unit and integration) with 10 s of
    # each fuzz target (label fuzz: docs/quality.md). The cross builds, a third and fourth
    # tree to compile, are `test-aarch64` (CI runs it after this) and `test-cross` (docs/quality.md,
    # "Suite time"). Every stage runs even when an earlier one failed (a stage whose build failed
    # is not run); the summary at the end shows each, and the exit is non-zero when any failed.
    ensure_packages "${BUILD_PACKAGES[@]}" "${DEMO_PACKAGES[@]}" "${SANITIZER_PACKAGES[@]}"
    ensure_hil_packages
    release_built=0
    build_preset release release-suite && release_built=1
    if [ $release_built = 1 ]; then
      run_stage "release tests" ctest --preset release-suite -j"$JOBS"
      install_decoder
    else
      skip_stage "release tests" "the release build failed"
    fi
    # The suite is compile-bound and the HIL VM runs on the real clock, leaving most of the CPU
    # idle: the asan tree builds meanwhile under SCHED_IDLE, so a waking VM thread always preempts
    # the compiler (nice 19 alone let 113 ms pass; docs/quality.md, "Suite time").
    ( chrt --idle -p 0 "$BASHPID" >/dev/null 2>&1 || renice -n 19 "$BASHPID" >/dev/null; build_preset asan ) &
    asan_build=$!
    if [ $release_built = 1 ]; then
      run_stage "HIL tests" ctest --preset release -L hil --output-on-failure
    else
      skip_stage "HIL tests" "the release build failed"
    fi
    if wait "$asan_build"; then
      run_stage "asan tests" ctest --preset asan -j"$JOBS" -LE hil
    else
      skip_stage "asan tests" "the asan build failed (build/asan.log)"
    fi
    print_summary
    ;;
  test-aarch64)
    # The unit tests cross-built for aarch64 under qemu-aarch64, with the case 3 comparison
    # against the release build (docs/cross.md); the whole cross suites are `test-cross`.
    ensure_packages "${BUILD_PACKAGES[@]}" "${AARCH64_PACKAGES[@]}"
    ensure_cross_sodium arm64
    [ -x build/release/bin/usv-trace-case3 ] || build_preset release
    build_preset aarch64 aarch64-unit
    ctest --preset aarch64-unit -j"$JOBS"
    ;;
  test-cross)
    # Cross builds under qemu (docs/cross.md): aarch64 (label cross, compared with release; the
    # 100 s case and lock-step simulations, minutes each under qemu, only natively), and armhf's
    # control, QP, MPC, CAN and HAL tests.
    ensure_packages "${BUILD_PACKAGES[@]}" "${CROSS_PACKAGES[@]}"
    ensure_cross_sodium arm64 armhf
    [ -x build/release/bin/usv-trace-case3 ] || build_preset release
    build_preset aarch64
    ctest --preset aarch64-quick -j"$JOBS"
    build_preset armhf
    ctest --preset armhf -j"$JOBS"
    ;;
  fuzz)
    # libFuzzer (clang) on the parsers, decoders and the QP solver: ./run.sh fuzz TARGET SECONDS
    # (TARGET `all` for every target in turn); docs/quality.md.
    [ $# -eq 3 ] || { echo "run.sh: fuzz needs TARGET SECONDS (tests/fuzz/run_fuzz.sh --help)" >&2; exit 2; }
    ensure_packages "${BUILD_PACKAGES[@]}" "${SANITIZER_PACKAGES[@]}"
    tests/fuzz/run_fuzz.sh "$2" "$3"
    ;;
  tsan)
    # ThreadSanitizer on the threaded parts (the sweep's workers): docs/quality.md.
    ensure_packages "${BUILD_PACKAGES[@]}"
    build_preset tsan
    ctest --preset tsan
    ;;
  lint)
    # clang-tidy (.clang-tidy) and cppcheck over control/, hal/ and firmware/ (docs/quality.md).
    ensure_packages "${BUILD_PACKAGES[@]}" clang-tidy cppcheck clang
    tests/lint/run_lint.sh
    ;;
  coverage)
    # Line and branch coverage of control/, hal/, firmware/ by the native tests (no HIL), gcovr
    # report in results/coverage/; fails below 90 % lines or 75 % branches in control/ or
    # hal/can/ (docs/quality.md, "Coverage").
    ensure_packages "${BUILD_PACKAGES[@]}" gcovr
    build_preset coverage
    tests/coverage/run_coverage.sh --no-build --jobs "$JOBS"
    ;;
  test-hil)
    # HIL in a VM alone (docs/hil.md, tests/hil); part of `./run.sh test`.
    ensure_packages "${BUILD_PACKAGES[@]}"
    ensure_hil_packages
    install_decoder
    build_preset release
    ctest --preset release -L hil --output-on-failure
    ;;
  build)
    [ $# -ge 2 ] || { echo "run.sh: build needs a preset (debug, release, asan, aarch64, armhf)" >&2; usage >&2; exit 2; }
    ensure_packages "${BUILD_PACKAGES[@]}"
    case "$2" in
      aarch64) ensure_packages "${CROSS_PACKAGES[@]}"; ensure_cross_sodium arm64 ;;
      armhf) ensure_packages "${CROSS_PACKAGES[@]}"; ensure_cross_sodium armhf ;;
      asan|fuzz) ensure_packages "${SANITIZER_PACKAGES[@]}" ;;
    esac
    build_preset "$2"
    ;;
  build-aarch64)
    ensure_packages "${BUILD_PACKAGES[@]}" "${CROSS_PACKAGES[@]}"
    ensure_cross_sodium arm64
    build_preset aarch64 aarch64-fw
    aarch64-linux-gnu-strip build/aarch64/bin/usv-fw
    file build/aarch64/bin/usv-fw
    ;;
  bench)
    # Timing, instruction counts and memory (docs/benchmarks.md); BENCH_BUILD_DIR overrides the
    # build tree (default build/release), BENCH_QUICK=1 shortens every run (a smoke test).
    ensure_packages "${BUILD_PACKAGES[@]}" valgrind python3
    tests/bench/run_bench.sh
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
