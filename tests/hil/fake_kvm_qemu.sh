#!/bin/bash
# A stand-in for qemu-system-x86_64 that imitates a broken KVM (tests/hil/test_accel.sh).
# FAKE_KVM=hang: under -accel kvm, print what a hanging guest prints ("Probing EDD") on the console
# and then nothing, forever. FAKE_KVM=works: run the real qemu with TCG in place of KVM.
# FAKE_KVM=hang-after-probe: works for the probe boot (kernel argument hil_probe=1), hangs after.
# Without -accel kvm: the real qemu, unchanged.
set -euo pipefail
real=${FAKE_KVM_REAL_QEMU:-qemu-system-x86_64}
args=("$@") kvm=0 probe=0 console=""
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    -accel) [ "${args[i + 1]}" = kvm ] && { kvm=1; args[i + 1]=tcg; } ;;
    -append) case "${args[i + 1]}" in *hil_probe=1*) probe=1 ;; esac ;;
    -serial) [ -z "$console" ] && console=${args[i + 1]#file:} ;;
  esac
done
hang() {
  printf 'SeaBIOS (version 1.16.2-debian-1.16.2-1)\r\nBooting from ROM...\r\nProbing EDD (edd=off to disable)... ok\r\n' >>"$console"
  exec sleep 100000
}
if [ $kvm = 1 ]; then
  case "${FAKE_KVM:-hang}" in
    hang) hang ;;
    hang-after-probe) [ $probe = 1 ] || hang ;;
    works) ;;
    *) echo "fake_kvm_qemu: FAKE_KVM must be hang, works or hang-after-probe" >&2; exit 2 ;;
  esac
fi
exec "$real" "${args[@]}"
