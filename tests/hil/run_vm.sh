#!/bin/bash
# CTest hil_vm_boot (docs/hil.md): the offline MPC reference runs (exact state; rtk sensors of seed
# SENSOR_SEED), then the HIL virtual machine.
#   run_vm.sh BIN_DIR OUT_DIR SENSORS_DURATION_S
# Exit 0, 1 on failure, 77 (skipped) only when qemu or Debian's kernel package cannot be had.
set -uo pipefail
# SENSORS_DURATION_S: the sensors run's length, set once in tests/hil/CMakeLists.txt (its check
# takes the same value).
[ $# -eq 3 ] || { echo "usage: run_vm.sh BIN_DIR OUT_DIR SENSORS_DURATION_S" >&2; exit 2; }
bin=$1 out=$2 sensors_duration=$3
here=$(cd "$(dirname "$0")" && pwd)
sensor_seed=3
rm -rf "$out/main" "$out/sensors" "$out/errors" "$out/offline" "$out/offline-rtk" "$out/timings.txt"
mkdir -p "$out"
if ! command -v qemu-system-x86_64 >/dev/null; then
  echo "SKIP: qemu-system-x86_64 is not installed and could not be installed (Debian package qemu-system-x86);"
  echo "      the HIL tests need it (./run.sh test installs it)."
  exit 77
fi
"$bin/usv-sim" run --case 3 --method nmpc --duration 40 --out "$out/offline" --quiet || { echo "offline run failed"; exit 1; }
"$bin/usv-sim" run --case 3 --method nmpc --duration $sensors_duration --sensors rtk --sensor-seed $sensor_seed --out "$out/offline-rtk" \
  --quiet || { echo "offline rtk run failed"; exit 1; }
# The kernel package is kept in the build tree between runs (work/kernel).
"$here/../../toolchain/hil-vm.sh" --bin "$bin" --out "$out" --work "$out/work" --kernel-dir "$out/work/kernel" \
  --duration 40 --error-duration 30 --sensors-duration $sensors_duration --sensor-seed $sensor_seed
rc=$?
[ $rc -eq 77 ] && { echo "SKIP: see the message above (hil-vm.sh)"; exit 77; }
[ $rc -eq 0 ] || { echo "hil-vm.sh failed ($rc): its message and the console's last lines are above; whole console: $out/console.log"; exit 1; }
exit 0
