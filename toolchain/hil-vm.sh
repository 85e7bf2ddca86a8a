#!/bin/bash
# Hardware-in-the-loop on real SocketCAN inside a QEMU virtual machine (docs/hil.md).
#
#   toolchain/hil-vm.sh --bin DIR --out DIR [--work DIR] [--duration S] [--error-duration S] [--no-error-tests]
#
# Builds an initramfs (busybox-static, usv-sim and usv-fw from --bin with the shared libraries ldd
# names, ip, tc, candump, cansend, cangen, the kernel modules can, can-raw, can-dev, vcan, sch_tbf
# of Debian's linux-image-amd64), boots that kernel in qemu-system-x86_64 (TCG, no KVM needed) and,
# inside: creates vcan0, logs it with candump -L, runs usv-sim hil --case 3 and three usv-fw, then
# a second, shorter run with the SocketCAN error checks (queue full, interface down/up, wrong DLC).
# The results come out over the second serial port as base64 of a tar.gz and land in --out:
#   main/{timeseries.csv,metrics.json,status.csv,hil_truth.csv,candump.log,usv-sim.log,fw*.log,*.rc,alive.txt}
#   errors/{...same...,events.txt,probe.txt}
#   console.log (the VM's console), timings.txt
# Exit: 0 the VM ran and results came out; 77 qemu or the kernel cannot be had (skip); 1 otherwise.
set -euo pipefail

die() { echo "hil-vm: $*" >&2; exit 1; }
skip() { echo "hil-vm: SKIP: $*" >&2; exit 77; }

bin="" out="" work="" duration=40 error_duration=30 error_tests=1
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --error-duration) error_duration=$2; shift 2 ;;
    --no-error-tests) error_tests=0; shift ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
[ -n "$bin" ] && [ -n "$out" ] || die "usage: $0 --bin DIR --out DIR [--work DIR] [--duration S]"
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "$bin" && pwd)
mkdir -p "$out"; out=$(cd "$out" && pwd)
work=${work:-$out/work}
mkdir -p "$work"; work=$(cd "$work" && pwd)
for b in usv-sim usv-fw; do [ -x "$bin/$b" ] || die "$bin/$b not built"; done

command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 not installed (Debian package qemu-system-x86)"
for tool in busybox cpio gzip candump cansend cangen ip tc ldd dpkg-deb; do
  command -v $tool >/dev/null || die "$tool not installed (see docs/hil.md for the packages)"
done
busybox_bin=$(command -v busybox)
ldd "$busybox_bin" >/dev/null 2>&1 && die "$busybox_bin is not static: install busybox-static"

# --- the kernel: Debian's linux-image-amd64 and the versioned package it depends on ------------
kdir=$work/kernel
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
for m in net/can/can net/can/can-raw drivers/net/can/dev/can-dev drivers/net/can/vcan net/sched/sch_tbf; do
  f=$(ls "$moddir/$m".ko* 2>/dev/null | head -n1) || true
  [ -n "$f" ] || die "kernel module $m not in $kver"
  case "$f" in
    *.ko.xz) xz -dc "$f" >"$root/modules/$(basename "$m").ko" ;;
    *.ko.zst) zstd -dqc "$f" >"$root/modules/$(basename "$m").ko" ;;
    *) cp "$f" "$root/modules/" ;;
  esac
done
for i in 0 1 2; do cp "$here/firmware/config/case3/vessel$i.conf" "$root/cfg/"; done
cat >"$root/init" <<EOF
#!/bin/sh
DURATION=$duration
ERROR_DURATION=$error_duration
ERROR_TESTS=$error_tests
EOF
cat >>"$root/init" <<'EOF'
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
echo "HIL: init at $(cut -d' ' -f1 /proc/uptime) s"
for m in can can-raw can-dev vcan sch_tbf; do insmod /modules/$m.ko || echo "HIL: insmod $m failed"; done
/usr/sbin/ip link add dev vcan0 type vcan && /usr/sbin/ip link set up vcan0 || echo "HIL: vcan0 could not be created"
/usr/sbin/ip -d link show vcan0

# run NAME SIM_DURATION: usv-sim hil and three usv-fw on vcan0, results in /out/NAME
start_run() {
  d=/out/$1
  mkdir -p $d
  candump -L vcan0 >$d/candump.log 2>$d/candump.err &
  CD=$!
  usv-sim hil --can vcan0 --case 3 --duration $2 --out $d >$d/usv-sim.log 2>&1 &
  SIM=$!
  sleep 1
  usv-fw --can vcan0 --vessel 1 --config /cfg/vessel1.conf >$d/fw1.log 2>&1 &
  F1=$!
  usv-fw --can vcan0 --vessel 2 --config /cfg/vessel2.conf >$d/fw2.log 2>&1 &
  F2=$!
  sleep 1
  usv-fw --can vcan0 --vessel 0 --config /cfg/vessel0.conf >$d/fw0.log 2>&1 &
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
  kill -TERM $CD 2>/dev/null; wait $CD
}

start_run main $DURATION
finish_run main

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
  start_run errors $ERROR_DURATION
  stamp() { echo "$(cut -d' ' -f1 /proc/uptime) $*" >>$ev; }
  stamp started
  sleep 8
  # wrong DLC: 129025 from vessel 1's sensors with 2 bytes; force command of vessel 1 with 3 bytes
  for k in 1 2 3 4 5; do cansend vcan0 09F80121#0102; cansend vcan0 08FF1111#FC9F01; done
  stamp wrong-dlc sent 5 + 5
  sleep 2
  # transmit queue full: a 16 kbit/s token bucket with a 256-byte queue on vcan0 (about 120
  # frames/s of the 550 offered): the rest is dropped at the qdisc and the senders get ENOBUFS.
  # A cangen stream (1 ms gap, its own ENOBUFS ignored) keeps the queue full at every phase of
  # the 0.1 s cycle: without it a usv-fw whose sends fell just after the queue drained met no
  # ENOBUFS in a whole window (one CI run, 2026-12-13).
  /usr/sbin/tc qdisc add dev vcan0 root tbf rate 16kbit burst 256 limit 256 && stamp tbf on
  cangen vcan0 -e -g 1 -i -n 5000 -L 8 -I 18FF0099 >$d/flood.txt 2>&1 &
  flood=$!
  sleep 2
  kill $flood 2>/dev/null || true
  wait $flood 2>/dev/null || true
  /usr/sbin/tc -s qdisc show dev vcan0 >>$ev
  /usr/sbin/tc qdisc del dev vcan0 root && stamp tbf off
  sleep 5
  /usr/sbin/ip link set vcan0 down && stamp vcan0 down
  sleep 2
  /usr/sbin/ip link set vcan0 up && stamp vcan0 up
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

# --- boot --------------------------------------------------------------------------------------
accel=tcg
[ -w /dev/kvm ] && accel=kvm
rm -f "$out/console.log" "$work/data.b64"
budget=$((duration + error_duration + 240))
t0=$(date +%s.%N)
set +e
timeout $budget qemu-system-x86_64 -accel $accel -m 768M -smp 2 -nographic -no-reboot \
  -kernel "$vmlinuz" -initrd "$work/initramfs.gz" \
  -append "console=ttyS0 quiet panic=-1 rdinit=/init" \
  -serial "file:$out/console.log" -serial "file:$work/data.b64" -monitor none -display none \
  -nic none </dev/null >"$work/qemu.log" 2>&1
rc=$?
set -e
t1=$(date +%s.%N)
echo "qemu exit $rc, wall $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}') s (accel $accel, kernel $kver)" >"$out/timings.txt"
grep '^HIL:' "$out/console.log" >>"$out/timings.txt" || true
[ $rc -eq 0 ] || { cat "$work/qemu.log" >&2; die "qemu failed or timed out after $budget s (exit $rc); console: $out/console.log"; }
tr -d '\r' <"$work/data.b64" | sed -n '/^HIL-DATA-BEGIN$/,/^HIL-DATA-END$/p' | sed '1d;$d' | base64 -d >"$work/out.tgz" ||
  die "no results came out of the VM (console: $out/console.log)"
tar xzf "$work/out.tgz" -C "$out"
cat "$out/timings.txt"
