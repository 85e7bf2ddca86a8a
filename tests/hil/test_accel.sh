#!/bin/bash
# CTest hil_accel (docs/hil.md, "Accelerator"): hil-vm.sh's choice of accelerator and its hang
# watchdog, against a stand-in qemu that imitates a KVM which hangs (fake_kvm_qemu.sh) and a fake
# /dev/kvm (a read-write file).
#   test_accel.sh BIN_DIR OUT_DIR KERNEL_DIR
# Exit 0, 1 on failure, 77 (skipped) when qemu is not installed.
set -uo pipefail
bin=$1 out=$2 kdir=$3
here=$(cd "$(dirname "$0")" && pwd)
vm=$here/../../toolchain/hil-vm.sh
command -v qemu-system-x86_64 >/dev/null || { echo "SKIP: qemu-system-x86_64 is not installed"; exit 77; }
rm -rf "$out"; mkdir -p "$out"
dev=$out/fake-kvm; : >"$dev"; chmod 666 "$dev"
failures=0
check() {  # check WHAT CONDITION...
  local what=$1; shift
  if "$@"; then echo "  ok    $what"; else echo "  FAIL  $what"; failures=$((failures + 1)); fi
}
# vm NAME [ENV=VALUE...] -- ARGS: runs hil-vm.sh, output in $out/NAME.{stdout,stderr,rc,s}
vm() {
  local name=$1; shift
  local envs=()
  while [ "$1" != -- ]; do envs+=("$1"); shift; done; shift
  local t0=$SECONDS
  env HIL_QEMU="$here/fake_kvm_qemu.sh" "${envs[@]}" "$vm" --bin "$bin" --out "$out/$name" \
    --work "$out/work" --kernel-dir "$kdir" "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"
  echo $? >"$out/$name.rc"
  echo $((SECONDS - t0)) >"$out/$name.s"
  sed 's/^/        /' "$out/$name.stdout" "$out/$name.stderr" | grep -v '^ *$' | tail -n 25
}
has() { grep -q -- "$2" "$out/$1.stdout" "$out/$1.stderr"; }
rc() { [ "$(cat "$out/$1.rc")" = "$2" ]; }
took_at_most() { [ "$(cat "$out/$1.s")" -le "$2" ]; }

echo "no /dev/kvm: TCG"
vm none HIL_KVM_DEVICE="$out/absent" -- --accel-only --duration 5 --sensors-duration 0 --no-error-tests
check "exit 0, 'accelerator tcg (no ...)'" eval 'rc none 0 && has none "accelerator tcg (no $out/absent)"'
[ "$(cat "$out/none.rc")" = 77 ] && { echo "SKIP: the kernel package cannot be had"; exit 77; }

echo "HIL_ACCEL=tcg: no probe"
vm forced HIL_KVM_DEVICE="$dev" HIL_ACCEL=tcg FAKE_KVM=hang -- --accel-only
check "exit 0, 'accelerator tcg (HIL_ACCEL=tcg)'" eval 'rc forced 0 && has forced "accelerator tcg (HIL_ACCEL=tcg)"'

echo "HIL_ACCEL=bogus: refused"
vm bogus HIL_ACCEL=bogus -- --accel-only
check "exit 2, one line naming the value" eval 'rc bogus 2 && has bogus "HIL_ACCEL must be auto, tcg or kvm, got .bogus."'

echo "a /dev/kvm that hangs: the probe falls back to TCG and says why"
vm hang HIL_KVM_DEVICE="$dev" FAKE_KVM=hang HIL_KVM_PROBE_S=8 -- --accel-only --duration 5 --sensors-duration 0 --no-error-tests
check "exit 0, 'accelerator tcg (... did not reach /init in 8 s ... Probing EDD ...)'" \
  eval 'rc hang 0 && has hang "accelerator tcg (.* did not reach /init in 8 s (last console line: Probing EDD"'
check "decided within the probe limit ($(cat "$out/hang.s") s <= 20 s, initramfs included)" took_at_most hang 20

echo "HIL_ACCEL=kvm on a hanging KVM: the watchdog stops the VM early, with the console tail"
vm watchdog HIL_KVM_DEVICE="$dev" HIL_ACCEL=kvm FAKE_KVM=hang HIL_SILENCE_S=6 -- --duration 5 --sensors-duration 0 --no-error-tests
check "exit 1, 'the VM hung: no console output for 6 s', console tail with 'Probing EDD'" \
  eval 'rc watchdog 1 && has watchdog "the VM hung: no console output for 6 s" && has watchdog "| Probing EDD"'
check "stopped after $(cat "$out/watchdog.s") s (<= 30 s, not the 285 s budget)" took_at_most watchdog 30

echo "a KVM that passes the probe (it is chosen) and hangs in the run: the run is done again under TCG"
vm retry HIL_KVM_DEVICE="$dev" FAKE_KVM=hang-after-probe HIL_SILENCE_S=10 HIL_KVM_PROBE_S=60 -- --duration 5 --sensors-duration 0 --no-error-tests
check "'accelerator kvm (a probe boot under KVM reached /init ...)'" \
  has retry "accelerator kvm (a probe boot under KVM reached /init in"
check "exit 0, 'again under TCG', results out, timings say tcg" \
  eval 'rc retry 0 && has retry "again under TCG" && [ -f "$out/retry/main/metrics.json" ] && grep -q "accel tcg: KVM hung after a good probe" "$out/retry/timings.txt"'

[ $failures -eq 0 ] && { echo PASS; exit 0; }
echo "FAILED: $failures check(s)"; exit 1
