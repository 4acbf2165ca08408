#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Runs tests/vcan/vcan_suite.sh on a kernel CAN stack: directly where this kernel has vcan (as root), or
# else inside Debian's own kernel (linux-image-amd64) booted under qemu-system-x86_64 with an initramfs
# built here from busybox-static, the CAN modules, the project's binaries (with their shared libraries)
# and can-utils. Results and logs come back through the serial console. Then, on this side, every kind of
# frame of the run's candump log is compared with docs/ntoa.dbc (check_dbc_lengths.py, canmatrix).
# Usage: run_vcan_suite.sh [--load] BUILD_DIR OUT_DIR [RATE_HZ|auto]
# --load: twice as many CPU-bound processes as this machine has cores run beside the suite, started here
# and always stopped on exit; the suite's checks must pass all the same (they run in lock-step).
# auto: 1000 Hz on a real kernel or under KVM; 50 Hz under software emulation (TCG), where scheduling
# hiccups of several milliseconds make a 1 kHz inter-process loop miss its drives (see docs/vcan.md).
set -u
load=0
if [ "${1:-}" = "--load" ]; then
  load=$((2 * $(nproc)))
  shift
fi
build=$(cd "$1" && pwd)
out=$(mkdir -p "$2" && cd "$2" && pwd)
rate=${3:-auto}
here=$(cd "$(dirname "$0")" && pwd)
bins="$build/apps/ntoa-controller $build/host_sim/ntoa-sim $build/host_sim/ntoa-candecode"
root=""
load_pids=()
cleanup() {
  for pid in "${load_pids[@]}"; do kill "$pid" 2>/dev/null; done
  [ -z "$root" ] || rm -rf "$root"
}
trap cleanup EXIT
for _ in $(seq "$load"); do
  sh -c 'while :; do :; done' &
  load_pids+=($!)
done
[ "$load" -eq 0 ] || echo "vcan: $load CPU-bound processes beside the suite ($(nproc) cores): ${load_pids[*]}"

# Every kind of frame (id, format, length) the run put on the wire, against the DBC.
check_against_dbc() {
  local py
  for py in python3 /usr/bin/python3; do "$py" -c 'import canmatrix.formats' 2>/dev/null && break; done
  if ! "$py" -c 'import canmatrix.formats' 2>/dev/null; then
    echo "FAIL: frames against docs/ntoa.dbc: no python3 with canmatrix (python3-canmatrix: run scripts/setup.sh)"
    return 1
  fi
  if [ ! -s "$out/candump_kinds.log" ]; then
    echo "FAIL: frames against docs/ntoa.dbc: the suite wrote no candump_kinds.log"
    return 1
  fi
  local kinds
  kinds=$(wc -l < "$out/candump_kinds.log")
  if "$py" "$here/check_dbc_lengths.py" "$here/../../docs/ntoa.dbc" "$out/candump_kinds.log"; then
    echo "ok: frames against docs/ntoa.dbc (canmatrix): each of the $kinds kinds of frame on the wire has its message's format and length"
  else
    echo "FAIL: frames against docs/ntoa.dbc (canmatrix): the frames above disagree with the DBC"
    return 1
  fi
}

if ip link add dev ntoa-probe0 type vcan 2>/dev/null; then
  ip link del dev ntoa-probe0
  [ "$rate" = auto ] && rate=1000
  echo "vcan: this kernel has vcan; running the suite directly at $rate Hz"
  mkdir -p "$out/bin"
  cp $bins "$out/bin/"
  "$here/vcan_suite.sh" "$out/bin" "$out" "$rate" "$load"; rc=$?
  check_against_dbc || rc=1
  exit "$rc"
fi

echo "vcan: this kernel has no vcan (ip link add ... type vcan refused); booting Debian's kernel under QEMU"
kernel=$(ls /boot/vmlinuz-*-amd64 2>/dev/null | sort -V | tail -n 1)
[ -n "$kernel" ] || { echo "vcan: no /boot/vmlinuz-*-amd64: install linux-image-amd64 (scripts/setup.sh does)"; exit 1; }
version=${kernel#/boot/vmlinuz-}
mods=/lib/modules/$version/kernel
for tool in qemu-system-x86_64 candump cansend canplayer busybox cpio; do
  command -v "$tool" > /dev/null || { echo "vcan: $tool missing: run scripts/setup.sh"; exit 1; }
done

root=$(mktemp -d)
mkdir -p "$root"/{bin,proc,sys,dev,tmp,ntoa/bin,lib/modules}
cp "$(command -v busybox)" "$root/bin/busybox"
for applet in $("$root/bin/busybox" --list); do [ -e "$root/bin/$applet" ] || ln -s busybox "$root/bin/$applet"; done
cp "$mods/net/can/can.ko" "$mods/net/can/can-raw.ko" "$mods/drivers/net/can/dev/can-dev.ko" "$mods/drivers/net/can/vcan.ko" "$root/lib/modules/"
cp $bins "$root/ntoa/bin/"
cp "$(command -v candump)" "$(command -v cansend)" "$(command -v canplayer)" "$root/bin/"
cp "$here/vcan_suite.sh" "$root/ntoa/"
# Shared libraries of every dynamic binary, at their own paths.
for b in $bins "$(command -v candump)" "$(command -v cansend)" "$(command -v canplayer)"; do
  for lib in $(ldd "$b" | grep -o '/[^ ]*'); do mkdir -p "$root$(dirname "$lib")"; cp -L "$lib" "$root$lib"; done
done
accel=tcg,thread=multi
[ -w /dev/kvm ] && accel=kvm
if [ "$rate" = auto ]; then if [ "$accel" = kvm ]; then rate=1000; else rate=50; fi; fi
echo "vcan: suite at $rate Hz ($accel)"
cat > "$root/init" <<INIT
#!/bin/sh
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
# Receive buffers that hold a whole run: a vCPU stalled by the host's load must not make the kernel drop
# frames for the controller or candump (a drop would make a check depend on the load).
echo 8388608 > /proc/sys/net/core/rmem_default; echo 8388608 > /proc/sys/net/core/rmem_max
echo "=== VCAN-BEGIN"
# Before the modules are loaded this kernel has no CAN support: the port's third error path.
msg=\$(/ntoa/bin/ntoa-controller --can vcan0 --scenario point 2>&1); rc=\$?
if [ "\$rc" -eq 2 ] && echo "\$msg" | grep -q "no CAN support"; then echo "ok: no kernel CAN support: \$msg"; nocan=0; else echo "FAIL: no kernel CAN support: rc=\$rc \$msg"; nocan=1; fi
for m in can can-raw can-dev vcan; do insmod /lib/modules/\$m.ko || echo "FAIL: insmod \$m"; done
sh /ntoa/vcan_suite.sh /ntoa/bin /tmp/out $rate $load; rc=\$?
[ "\$nocan" -eq 0 ] || rc=1
for f in /tmp/out/*.json /tmp/out/*.txt; do echo "=== FILE \$(basename \$f)"; cat "\$f"; echo "=== END"; done
echo "=== FILE candump_head.log"; head -n 300 /tmp/out/candump.log; echo "=== END"  # the whole log stays in the VM
echo "=== FILE candump_kinds.log"; cat /tmp/out/candump_kinds.log; echo "=== END"     # the first frame of each id, format and length
echo "=== VCAN-RC \$rc"
poweroff -f
INIT
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc 2>/dev/null | gzip -1 > "$out/initrd.gz")
start=$(date +%s)
timeout 600 qemu-system-x86_64 -accel "$accel" -smp 2 -m 1024 -nographic -no-reboot -kernel "$kernel" -initrd "$out/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1" > "$out/console.txt" 2>&1
echo "vcan: VM ran $(( $(date +%s) - start )) s ($accel)"
tr -d '\r' < "$out/console.txt" | awk -v dir="$out" '
  /^=== FILE / { file = dir "/" $3; printf "" > file; next }
  /^=== END/ { file = ""; next }
  file != "" { print >> file; next }
  /=== VCAN-BEGIN/ { on = 1; next }
  /^=== VCAN-RC/ { on = 0 }
  on { print }'
rc=$(tr -d '\r' < "$out/console.txt" | sed -n 's/^=== VCAN-RC \([0-9]*\).*/\1/p')
[ -n "$rc" ] || { echo "vcan: the VM did not report a result; console in $out/console.txt"; tail -n 20 "$out/console.txt"; exit 1; }
check_against_dbc || rc=1
exit "$rc"
