#!/bin/bash
# Hardware-in-the-loop on real SocketCAN inside a QEMU virtual machine (docs/hil.md).
#
#   toolchain/hil-vm.sh --bin DIR --out DIR [--work DIR] [--kernel-dir DIR] [--duration S]
#                       [--error-duration S] [--no-error-tests] [--netem SPEC|none] [--accel-only]
#                       [--sensors-duration S] [--sensor-seed N]
#
# Builds an initramfs (busybox-static, usv-sim and usv-fw from --bin with the shared libraries ldd
# names, ip, tc, candump, cansend, cangen, the kernel modules can, can-raw, can-dev, vcan, sch_tbf,
# sch_netem of Debian's linux-image-amd64, kept in --kernel-dir, default WORK/kernel), boots that
# kernel in qemu-system-x86_64 and, inside: brings lo up, creates vcan0, vcan1, vcan2 (one bus per
# vessel), makes a fresh fleet key (/cfg/fleet.key, 32 random bytes, mode 600, never printed), puts
# `tc qdisc add dev lo root netem SPEC` on the loopback interface that carries the fleet link
# (default SPEC: "delay 100ms loss 10%"; none: no qdisc), logs each bus with candump -L, runs
# usv-sim hil --case 3 --can vcan0,vcan1,vcan2 and usv-fw i on vcan<i>, then (netem removed) the
# sensors run (usv-sim hil --sensors rtk --sensor-seed N, the usv-fw with their estimators, from
# usv-sim firmware-config --sensors rtk --hil; --sensors-duration 0: none), then a
# shorter run with the SocketCAN error checks (queue full and interface down/up on every
# bus, wrong DLC on vcan1). The results come out over the second serial port as base64 of a tar.gz
# and land in --out:
#   main/{timeseries.csv,metrics.json,status.csv,hil_truth.csv,candump{0,1,2}.log,usv-sim.log,fw*.log,
#         *.rc,alive.txt,netem.txt,ping.txt,key.txt}
#   sensors/{...as main, candump{0,1,2}.log holding 126992, 130578 and 128259 only...}
#   errors/{...same but the candump logs...,events.txt,probe.txt}
#   console.log (the VM's console), timings.txt
# Accelerator: KVM when a short probe boot under KVM reaches /init, else TCG; one line says which
# and why. --accel-only stops after that line. Environment: HIL_ACCEL=auto|tcg|kvm (default auto;
# kvm skips the probe), HIL_KVM_PROBE_S (probe limit, default 20), HIL_SILENCE_S (a console silent
# this long is a hang, default 60), HIL_QEMU (the qemu binary), HIL_KVM_DEVICE (default /dev/kvm).
# Exit: 0 the VM ran and results came out; 77 qemu or the kernel cannot be had (skip); 2 bad
# arguments; 1 otherwise (a hang is reported with the console's last lines).
set -euo pipefail

die() { echo "hil-vm: $*" >&2; exit 1; }
skip() { echo "hil-vm: SKIP: $*" >&2; exit 77; }

bin="" out="" work="" kdir="" duration=40 error_duration=30 error_tests=1 accel_only=0 sensors_duration=40 sensor_seed=3
netem="delay 100ms loss 10%"
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --error-duration) error_duration=$2; shift 2 ;;
    --no-error-tests) error_tests=0; shift ;;
    --sensors-duration) sensors_duration=$2; shift 2 ;;
    --sensor-seed) sensor_seed=$2; shift 2 ;;
    --netem) netem=$2; shift 2 ;;
    --kernel-dir) kdir=$2; shift 2 ;;
    --accel-only) accel_only=1; shift ;;
    -h|--help) sed -n '2,/^set /{/^#/p}' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "hil-vm: unknown argument '$1' (--help)" >&2; exit 2 ;;
  esac
done
qemu=${HIL_QEMU:-qemu-system-x86_64}
kvm_device=${HIL_KVM_DEVICE:-/dev/kvm}
accel_request=${HIL_ACCEL:-auto}
probe_s=${HIL_KVM_PROBE_S:-20}
silence_s=${HIL_SILENCE_S:-60}
for v in probe_s silence_s; do
  case "${!v}" in ''|*[!0-9]*|0) echo "hil-vm: HIL_KVM_PROBE_S and HIL_SILENCE_S must be whole seconds > 0" >&2; exit 2 ;; esac
done
case "$accel_request" in auto|tcg|kvm) ;; *) echo "hil-vm: HIL_ACCEL must be auto, tcg or kvm, got '$accel_request'" >&2; exit 2 ;; esac
case "$netem" in
  *[!A-Za-z0-9%.\ ]*|'') echo "hil-vm: --netem: letters, digits, '.', '%' and spaces only (e.g. 'delay 100ms loss 10%'), or none" >&2; exit 2 ;;
esac
for v in duration error_duration sensors_duration sensor_seed; do
  case "${!v}" in ''|*[!0-9]*) echo "hil-vm: --${v/_/-} must be whole seconds, got '${!v}'" >&2; exit 2 ;; esac
done
[ -n "$bin" ] && [ -n "$out" ] || { echo "hil-vm: --bin DIR and --out DIR are required (--help)" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$bin" && pwd)
mkdir -p "$out"; out=$(cd "$out" && pwd)
work=${work:-$out/work}
mkdir -p "$work"; work=$(cd "$work" && pwd)
for b in usv-sim usv-fw; do [ -x "$bin/$b" ] || die "$bin/$b not built"; done

command -v "$qemu" >/dev/null || skip "$qemu not installed (Debian package qemu-system-x86)"
for tool in busybox cpio gzip candump cansend cangen ip tc ldd dpkg-deb; do
  command -v $tool >/dev/null || die "$tool not installed (see docs/hil.md for the packages)"
done
busybox_bin=$(command -v busybox)
ldd "$busybox_bin" >/dev/null 2>&1 && die "$busybox_bin is not static: install busybox-static"

# --- the kernel: Debian's linux-image-amd64 and the versioned package it depends on ------------
kdir=${kdir:-$work/kernel}
mkdir -p "$kdir"; kdir=$(cd "$kdir" && pwd)
if ! ls "$kdir"/x/boot/vmlinuz-* >/dev/null 2>&1; then
  mkdir -p "$kdir"
  ( cd "$kdir" && rm -f ./*.deb &&
    apt-get download linux-image-amd64 >download.log 2>&1 &&
    dep=$(dpkg-deb -f linux-image-amd64_*.deb Depends | sed 's/ (.*//; s/,.*//; s/|.*//' | tr -d ' ') &&
    apt-get download "$dep" >>download.log 2>&1 &&
    dpkg-deb -x "$(ls linux-image-[0-9]*.deb | head -n1)" x ) ||
    skip "cannot download Debian's linux-image-amd64 (apt-get download failed: $kdir/download.log)"
fi
vmlinuz=$(ls "$kdir"/x/boot/vmlinuz-* | head -n1)
kver=${vmlinuz##*/vmlinuz-}
moddir=$kdir/x/lib/modules/$kver/kernel

# --- the initramfs ------------------------------------------------------------------------------
# Built once, when first needed: the probe boots it too.
initramfs_built=0
build_initramfs() {
  [ $initramfs_built = 1 ] && return 0
  # Reused from an earlier run in the same WORK when nothing it is made of has changed.
  local stamp
  stamp=$(cat "$0" "$bin/usv-sim" "$bin/usv-fw" "$busybox_bin" "$here"/firmware/config/case3/vessel*.conf |
    md5sum | cut -d' ' -f1)-$kver-$duration-$error_duration-$error_tests-$sensors_duration-$sensor_seed-$(echo "$netem" | tr -c 'A-Za-z0-9%.\n' _)
  if [ -f "$work/initramfs.gz" ] && [ "$(cat "$work/initramfs.stamp" 2>/dev/null)" = "$stamp" ]; then
    initramfs_built=1; return 0
  fi
  rm -f "$work/initramfs.stamp"
  root=$work/root
  rm -rf "$root"
  mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,lib,lib64,etc,proc,sys,dev,tmp,out,cfg,modules}
  cp "$busybox_bin" "$root/bin/busybox"
  for applet in $("$busybox_bin" --list); do
    [ -e "$root/bin/$applet" ] || ln -s busybox "$root/bin/$applet"
  done
  copy_with_libs() {  # copy_with_libs FILE DEST: the binary and every library ldd lists
    local file=$1 dest=$2
    cp "$file" "$root/$dest"
    ldd "$file" | grep -o '/[^ ]*' | while read -r lib; do
      [ -e "$root$lib" ] && continue
      mkdir -p "$root$(dirname "$lib")"
      cp -L "$lib" "$root$lib"
    done
}
copy_with_libs "$bin/usv-sim" usr/bin/usv-sim
copy_with_libs "$bin/usv-fw" usr/bin/usv-fw
for tool in ip tc candump cansend cangen; do
  rm -f "$root/bin/$tool"  # busybox may have its own ip/tc: use iproute2's (vcan, qdiscs)
  copy_with_libs "$(command -v $tool)" usr/sbin/$tool
done
for m in net/can/can net/can/can-raw drivers/net/can/dev/can-dev drivers/net/can/vcan net/sched/sch_tbf net/sched/sch_netem; do
  f=$(ls "$moddir/$m".ko* 2>/dev/null | head -n1) || true
  [ -n "$f" ] || die "kernel module $m not in $kver"
  case "$f" in
    *.ko.xz) xz -dc "$f" >"$root/modules/$(basename "$m").ko" ;;
    *.ko.zst) zstd -dqc "$f" >"$root/modules/$(basename "$m").ko" ;;
    *) cp "$f" "$root/modules/" ;;
  esac
done
for i in 0 1 2; do cp "$here/firmware/config/case3/vessel$i.conf" "$root/cfg/"; done
# The sensors run's configurations: estimator = on with the rtk profile's keys, written by the
# usv-sim being tested (its latencies less the HIL's publication lead: docs/hil.md).
mkdir -p "$root/cfg/rtk"
for i in 0 1 2; do
  "$bin/usv-sim" firmware-config --case 3 --vessel $i --sensors rtk --hil >"$root/cfg/rtk/vessel$i.conf" ||
    die "usv-sim firmware-config --sensors rtk --hil failed"
done
cat >"$root/init" <<EOF
#!/bin/sh
DURATION=$duration
ERROR_DURATION=$error_duration
ERROR_TESTS=$error_tests
SENSORS_DURATION=$sensors_duration
SENSOR_SEED=$sensor_seed
NETEM="$netem"
EOF
cat >>"$root/init" <<'EOF'
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
# The accelerator probe (hil-vm.sh, choose_accel): reaching this line is the proof.
if grep -q hil_probe=1 /proc/cmdline; then echo HIL-PROBE-OK; poweroff -f; fi
echo "HIL: init at $(cut -d' ' -f1 /proc/uptime) s"
# A heartbeat on the console: the host's watchdog takes 60 s of silence for a hang.
( while :; do sleep 10; echo "HIL: alive at $(cut -d' ' -f1 /proc/uptime) s"; done ) &
for m in can can-raw can-dev vcan sch_tbf sch_netem; do insmod /modules/$m.ko || echo "HIL: insmod $m failed"; done
# The fleet link runs over UDP on 127.0.0.1 (the configurations' link.bind and link.peers): lo up.
/usr/sbin/ip link set up lo || echo "HIL: lo could not be brought up"
# One CAN bus per vessel, as at sea: vessel i's sensors (0x20 + i) and controller (0x10 + i) on
# vcan<i> only; nothing connects two of them.
for i in 0 1 2; do
  /usr/sbin/ip link add dev vcan$i type vcan && /usr/sbin/ip link set up vcan$i || echo "HIL: vcan$i could not be created"
done
/usr/sbin/ip -br link show
# The fleet key: made fresh at every boot, 32 random bytes, private from its creation (umask 077,
# then mode 600), never printed; the configurations name it fleet.key, beside them in /cfg.
(umask 077 && head -c 32 /dev/urandom >/cfg/fleet.key) && chmod 600 /cfg/fleet.key || echo "HIL: the key file could not be made"
# The sensors run's configurations expect it beside them too.
(umask 077 && cp /cfg/fleet.key /cfg/rtk/fleet.key) && chmod 600 /cfg/rtk/fleet.key || echo "HIL: the key file could not be copied"

# run NAME SIM_DURATION [nolog|FILTER] [CFG_DIR] [USV_SIM_ARGS]: usv-sim hil on vcan0,vcan1,vcan2 and
# usv-fw i on vcan<i> (configuration CFG_DIR/vessel<i>.conf, default /cfg), results in /out/NAME;
# each bus logged by candump unless nolog (the errors run: nothing reads its logs, and three
# candumps formatting the three cangen floods cost the emulated CPU ticks); FILTER: candump's
# filters (",ID:MASK,...": the sensors run logs only the PGNs it checks, the samples' 350 frames/s
# per bus are not formatted)
start_run() {
  d=/out/$1
  cfg=${4:-/cfg}
  mkdir -p $d
  stat -c '%a %s' $cfg/fleet.key >$d/key.txt  # its mode and size, never its bytes
  cp $cfg/vessel0.conf $cfg/vessel1.conf $cfg/vessel2.conf $d/  # what the usv-fw ran with (no key)
  CD0="" CD1="" CD2=""
  if [ "$3" != nolog ]; then
    for i in 0 1 2; do
      candump -L vcan$i$3 >$d/candump$i.log 2>$d/candump$i.err &
      eval CD$i=\$!
    done
  fi
  usv-sim hil --can vcan0,vcan1,vcan2 --case 3 --duration $2 --out $d $5 >$d/usv-sim.log 2>&1 &
  SIM=$!
  sleep 1
  usv-fw --can vcan1 --vessel 1 --config $cfg/vessel1.conf >$d/fw1.log 2>&1 &
  F1=$!
  usv-fw --can vcan2 --vessel 2 --config $cfg/vessel2.conf >$d/fw2.log 2>&1 &
  F2=$!
  sleep 1
  usv-fw --can vcan0 --vessel 0 --config $cfg/vessel0.conf >$d/fw0.log 2>&1 &
  F0=$!
  echo "HIL: run $1 started at $(cut -d' ' -f1 /proc/uptime) s"
}
finish_run() {
  d=/out/$1
  wait $SIM
  echo $? >$d/usv-sim.rc
  echo "HIL: usv-sim of $1 ended at $(cut -d' ' -f1 /proc/uptime) s rc $(cat $d/usv-sim.rc)"
  : >$d/alive.txt
  for v in 0 1 2; do
    eval pid=\$F$v
    if kill -0 $pid 2>/dev/null; then echo "fw$v alive" >>$d/alive.txt; else echo "fw$v dead" >>$d/alive.txt; fi
    kill -TERM $pid 2>/dev/null
  done
  for v in 0 1 2; do eval pid=\$F$v; wait $pid; echo $? >$d/fw$v.rc; done
  sleep 0.2
  for i in 0 1 2; do eval pid=\$CD$i; [ -n "$pid" ] && { kill -TERM $pid 2>/dev/null; wait $pid; }; done
}

# The fleet link's impairment: netem on lo, the interface every datagram of the link crosses once
# (sender's socket -> lo's egress qdisc -> loopback -> receiver's socket; each unicast copy to each
# peer is its own datagram, delayed and lost on its own). ping crosses it twice (request and reply).
mkdir -p /out/main
echo "spec $NETEM" >/out/main/netem.txt
if [ "$NETEM" != none ]; then
  /usr/sbin/tc qdisc add dev lo root netem $NETEM || echo "HIL: netem could not be put on lo"
fi
/usr/sbin/tc qdisc show dev lo >>/out/main/netem.txt
ping -c 10 -i 0.2 -W 2 127.0.0.1 >/out/main/ping.txt 2>&1
echo "before" >>/out/main/netem.txt
/usr/sbin/tc -s qdisc show dev lo >>/out/main/netem.txt
start_run main $DURATION
finish_run main
echo "after" >>/out/main/netem.txt
/usr/sbin/tc -s qdisc show dev lo >>/out/main/netem.txt
[ "$NETEM" != none ] && /usr/sbin/tc qdisc del dev lo root

# The sensors run (no netem: it is about the sensing; offline the link is ideal): the simulated rtk
# sensors' samples on each bus, each usv-fw on its estimator. candump logs only 126992 (the
# control: it must be there), 130578 and 128259 (they must not: the standard sensor set).
if [ "$SENSORS_DURATION" -gt 0 ]; then
  start_run sensors $SENSORS_DURATION ,01F01000:03FFFF00,01FE1200:03FFFF00,01F50300:03FFFF00 /cfg/rtk \
    "--sensors rtk --sensor-seed $SENSOR_SEED"
  finish_run sensors
fi

if [ "$ERROR_TESTS" = 1 ]; then
  d=/out/errors
  mkdir -p $d
  ev=$d/events.txt
  # Probe: does a tiny txqueuelen alone give ENOBUFS on vcan0? (vcan transmits synchronously)
  /usr/sbin/ip link set vcan0 txqueuelen 1
  cangen vcan0 -e -g 0 -n 20000 -L 8 -I 18FF0099 >$d/probe.txt 2>&1
  echo "cangen rc $? (txqueuelen 1)" >>$d/probe.txt
  /usr/sbin/ip -s link show vcan0 >>$d/probe.txt
  /usr/sbin/ip link set vcan0 txqueuelen 0
  start_run errors $ERROR_DURATION nolog
  stamp() { echo "$(cut -d' ' -f1 /proc/uptime) $*" >>$ev; }
  stamp started
  sleep 8
  # wrong DLC on vessel 1's bus: 129025 from its sensors with 2 bytes; its force command with 3 bytes
  for k in 1 2 3 4 5; do cansend vcan1 09F80121#0102; cansend vcan1 08FF1111#FC9F01; done
  stamp wrong-dlc sent 5 + 5 on vcan1
  sleep 2
  # transmit queue full on every vessel's bus: a 16 kbit/s token bucket with a 256-byte queue
  # (about 120 frames/s) on each vcan<i>, and beside each a cangen stream (1 ms gap, its own
  # ENOBUFS ignored) that keeps the queue full at every phase of the 0.1 s cycle: every sender on
  # every bus gets ENOBUFS (without the stream one CI run, 2026-12-13, had a usv-fw whose sends
  # fell just after the queue drained and met none).
  floods=""
  for i in 0 1 2; do
    /usr/sbin/tc qdisc add dev vcan$i root tbf rate 16kbit burst 256 limit 256 && stamp tbf on vcan$i
    cangen vcan$i -e -g 1 -i -n 5000 -L 8 -I 18FF0099 >$d/flood$i.txt 2>&1 &
    floods="$floods $!"
  done
  sleep 2
  for p in $floods; do kill $p 2>/dev/null; wait $p 2>/dev/null; done
  for i in 0 1 2; do
    echo "vcan$i:" >>$ev
    /usr/sbin/tc -s qdisc show dev vcan$i >>$ev
    /usr/sbin/tc qdisc del dev vcan$i root && stamp tbf off vcan$i
  done
  sleep 5
  # every vessel's bus down for 2 s, then up
  for i in 0 1 2; do /usr/sbin/ip link set vcan$i down && stamp vcan$i down; done
  sleep 2
  for i in 0 1 2; do /usr/sbin/ip link set vcan$i up && stamp vcan$i up; done
  finish_run errors
  stamp finished
fi
echo "HIL: packing results at $(cut -d' ' -f1 /proc/uptime) s"
stty -F /dev/ttyS1 raw -echo 2>/dev/null
(cd /out && tar czf /tmp/out.tgz .)
echo "HIL-DATA-BEGIN" >/dev/ttyS1
base64 /tmp/out.tgz >/dev/ttyS1
echo "HIL-DATA-END" >/dev/ttyS1
echo "HIL: done at $(cut -d' ' -f1 /proc/uptime) s"
sync
poweroff -f
EOF
chmod +x "$root/init"
( cd "$root" && find . | cpio -o -H newc --quiet | gzip -1 ) >"$work/initramfs.gz"
initramfs_built=1
}

# --- the accelerator: KVM only where a probe boot proves it works -----------------------------
# Some machines have a /dev/kvm that opens but hangs the guest (nested virtualization: the kernel
# stops after "Probing EDD" and prints nothing more). So KVM is used only after a short boot of the
# same kernel and initramfs (kernel argument hil_probe=1: /init prints HIL-PROBE-OK and powers off)
# has printed its marker within HIL_KVM_PROBE_S seconds; otherwise TCG, and one line says why.
choose_accel() {
  case "$accel_request" in
    tcg) accel=tcg; accel_why="HIL_ACCEL=tcg"; return 0 ;;
    kvm)
      [ -r "$kvm_device" ] && [ -w "$kvm_device" ] || die "HIL_ACCEL=kvm but $kvm_device cannot be opened read-write"
      accel=kvm; accel_why="HIL_ACCEL=kvm (no probe)"; return 0 ;;
    auto) ;;
  esac
  if [ ! -e "$kvm_device" ]; then
    accel=tcg; accel_why="no $kvm_device"; return 0
  fi
  if ! [ -r "$kvm_device" ] || ! [ -w "$kvm_device" ]; then
    accel=tcg; accel_why="$kvm_device is not read-write for this user"; return 0
  fi
  build_initramfs
  local t0=$SECONDS st=0
  run_vm kvm "hil_probe=1" "$work/probe-console.log" /dev/null "$probe_s" "$probe_s" || st=$?
  if [ $st -eq 0 ] && grep -q HIL-PROBE-OK "$work/probe-console.log"; then
    accel=kvm; accel_why="a probe boot under KVM reached /init in $((SECONDS - t0)) s"
  elif [ $st -eq 2 ] || [ $st -eq 3 ]; then
    accel=tcg
    accel_why="$kvm_device is present but a probe boot under KVM did not reach /init in $probe_s s (last console line: $(last_line "$work/probe-console.log"))"
  else
    accel=tcg
    accel_why="$kvm_device is present but qemu -accel kvm failed (exit $vm_rc: $(last_line "$work/qemu.log"))"
  fi
}

last_line() {  # the last non-empty line of a file, printable characters only, or "none"
  local l
  l=$(tr -d '\r' <"$1" 2>/dev/null | tr -c '[:print:]\n' ' ' | sed '/^ *$/d' | tail -n 1)
  echo "${l:-none}"
}

# run_vm ACCEL EXTRA_CMDLINE CONSOLE DATA BUDGET_S SILENCE_S
# Boots the VM and watches its console: a console that stays silent SILENCE_S seconds (from the
# start or from its last output; /init prints a heartbeat every 10 s) is a hang, killed at once.
# Returns 0 powered off cleanly, 1 qemu failed (vm_rc), 2 hung (silent), 3 over BUDGET_S.
run_vm() {
  local accel=$1 extra=$2 console=$3 data=$4 budget=$5 silence=$6
  rm -f "$console"; : >"$console"
  [ "$data" = /dev/null ] || { rm -f "$data"; : >"$data"; }
  "$qemu" -accel "$accel" -m 768M -smp 2 -nographic -no-reboot \
    -kernel "$vmlinuz" -initrd "$work/initramfs.gz" \
    -append "console=ttyS0 panic=-1 rdinit=/init $extra" \
    -serial "file:$console" -serial "file:$data" -monitor none -display none \
    -nic none </dev/null >"$work/qemu.log" 2>&1 &
  local pid=$! start=$SECONDS last_change=$SECONDS size last_size=0
  vm_rc=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.5
    size=$(stat -c %s "$console" 2>/dev/null || echo 0)
    if [ "$size" != "$last_size" ]; then last_size=$size; last_change=$SECONDS; fi
    if [ $((SECONDS - last_change)) -ge "$silence" ]; then
      kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
      vm_silent_s=$((SECONDS - last_change)); return 2
    fi
    if [ $((SECONDS - start)) -ge "$budget" ]; then
      kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; return 3
    fi
  done
  wait "$pid" || vm_rc=$?
  [ "$vm_rc" -eq 0 ] || return 1
  return 0
}

console_tail() {  # the last lines of the console, indented, control characters removed
  tr -d '\r' <"$1" 2>/dev/null | tr -c '[:print:]\n' ' ' | sed '/^ *$/d' | tail -n 15 | sed 's/^/  | /' >&2
}

accel="" accel_why=""
choose_accel
echo "hil-vm: accelerator $accel ($accel_why)"
[ "$accel_only" = 1 ] && exit 0

# --- boot ----------------------------------------------------------------------------------------
build_initramfs
rm -f "$out/console.log" "$work/data.b64"
budget=$((duration + error_duration + sensors_duration + 240))
t0=$(date +%s.%N)
st=0
run_vm "$accel" "" "$out/console.log" "$work/data.b64" "$budget" "$silence_s" || st=$?
if [ $st -eq 2 ] && [ "$accel" = kvm ] && [ "$accel_request" = auto ]; then
  echo "hil-vm: the VM hung under KVM (no console output for $vm_silent_s s after the probe had passed); again under TCG" >&2
  console_tail "$out/console.log"
  accel=tcg accel_why="KVM hung after a good probe"
  t0=$(date +%s.%N) st=0
  run_vm "$accel" "" "$out/console.log" "$work/data.b64" "$budget" "$silence_s" || st=$?
fi
t1=$(date +%s.%N)
echo "qemu exit $vm_rc, wall $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}') s (accel $accel: $accel_why; kernel $kver)" >"$out/timings.txt"
tr -d '\r' <"$out/console.log" | grep -o 'HIL: .*' | grep -v '^HIL: alive' >>"$out/timings.txt" || true
case $st in
  0) ;;
  1) cat "$work/qemu.log" >&2; console_tail "$out/console.log"; die "qemu failed (exit $vm_rc, accel $accel); console: $out/console.log" ;;
  2) echo "hil-vm: the VM hung: no console output for $vm_silent_s s (accel $accel, limit HIL_SILENCE_S=$silence_s s); console tail:" >&2
     console_tail "$out/console.log"; die "VM hang (console: $out/console.log)" ;;
  3) console_tail "$out/console.log"; die "the VM ran past its budget of $budget s (accel $accel); console: $out/console.log" ;;
esac
tr -d '\r' <"$work/data.b64" | sed -n '/^HIL-DATA-BEGIN$/,/^HIL-DATA-END$/p' | sed '1d;$d' | base64 -d >"$work/out.tgz" ||
  { console_tail "$out/console.log"; die "no results came out of the VM (console: $out/console.log)"; }
tar xzf "$work/out.tgz" -C "$out"
cat "$out/timings.txt"
