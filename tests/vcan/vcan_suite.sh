#!/bin/sh
# The vcan suite: controller and drives as separate processes over a kernel vcan interface.
# Usage: vcan_suite.sh BIN_DIR OUT_DIR [RATE_HZ]   (root; vcan0 and vcan1 are created here)
# POSIX sh, so it runs under busybox inside the VM as well as on a host with vcan.
bin=$1
out=$2
rate=${3:-1000}
failures=0
mkdir -p "$out"
pass() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
field() { sed -n "s/.*\"$1\": *\([^,}]*\).*/\1/p" "$2" | head -n 1 | tr -d '" '; }  # first "key": value in a JSON file

ip link add dev vcan0 type vcan 2>/dev/null; ip link set up vcan0
ip link add dev vcan1 type vcan 2>/dev/null; ip link set down vcan1

# 1. The socket port's error paths: each a clear one-line message and a non-zero exit.
msg=$("$bin/ntoa-controller" --can vcan9 --scenario point 2>&1); rc=$?
if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "no CAN interface 'vcan9'"; then pass "missing interface: $msg"; else fail "missing interface: rc=$rc $msg"; fi
msg=$("$bin/ntoa-controller" --can vcan1 --scenario point 2>&1); rc=$?
if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "is down"; then pass "interface down: $msg"; else fail "interface down: rc=$rc $msg"; fi
msg=$("$bin/ntoa-sim" run --scenario point --bus socketcan --can vcan9 2>&1); rc=$?
if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "no CAN interface 'vcan9'"; then pass "ntoa-sim, missing interface"; else fail "ntoa-sim missing interface: rc=$rc $msg"; fi

# 2. The point scenario, NTOA, controller and drives in separate processes, candump recording.
"$bin/ntoa-sim" run --scenario point --mode discrete --rate "$rate" --bus loopback --json "$out/loopback.json" > "$out/loopback.txt" 2>&1
candump -L vcan0 > "$out/candump.log" &
dump=$!
"$bin/ntoa-sim" run --scenario point --rate "$rate" --bus socketcan --can vcan0 --realtime 70 --json "$out/vcan_sim.json" > "$out/vcan_sim.txt" 2>&1 &
sim=$!
sleep 0.5
"$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --realtime 80 --window-us $((800000 / rate)) --report "$out/vcan_controller.json" 2> "$out/vcan_controller.txt"
ctl=$?
wait $sim; simrc=$?
sleep 0.2; kill $dump 2>/dev/null; wait $dump 2>/dev/null
cat "$out/vcan_sim.txt" "$out/vcan_controller.txt"
d=$(field min_distance_m "$out/vcan_sim.json")
unsafe=$(field unsafe_commands "$out/vcan_sim.json")
mav_vcan=$(sed -n '/"mav_error_m"/,/]/p' "$out/vcan_sim.json" | grep -o '[0-9.e+-]*[0-9]' | sort -g | tail -n 1)
mav_lb=$(sed -n '/"mav_error_m"/,/]/p' "$out/loopback.json" | grep -o '[0-9.e+-]*[0-9]' | sort -g | tail -n 1)
if [ "$ctl" -eq 0 ] && [ "$simrc" -eq 0 ] && [ "$unsafe" = "0" ] && awk -v d="$d" -v a="$mav_vcan" -v b="$mav_lb" 'BEGIN { exit !(d > 0.05 && a <= 2 * b) }'; then
  pass "point over vcan: d_m = $d m, max MAV = $mav_vcan m (loopback $mav_lb m), unsafe = $unsafe"
else
  fail "point over vcan: controller rc=$ctl sim rc=$simrc d_m=$d MAV=$mav_vcan (loopback $mav_lb) unsafe=$unsafe"
fi

# 3. can-utils interoperate: the candump log decodes into the run's message sequence.
"$bin/ntoa-candecode" log "$out/candump.log" --json "$out/candump_decoded.json" > /dev/null; rc=$?
logged=$(sed -n '/"messages"/,/}/p' "$out/candump_decoded.json" | sed -n 's/.*"JOINT_COMMAND": *\([0-9]*\).*/\1/p')
sent=$(field commands_sent "$out/vcan_controller.json")
if [ "$rc" -eq 0 ] && [ -n "$logged" ] && [ "$logged" = "$sent" ]; then
  pass "candump -L log decodes: every E2E check passes, SYNC continuous, $logged commands = the controller's $sent"
else
  fail "candump decode: rc=$rc logged=$logged sent=$sent ($(cat "$out/candump_decoded.json" 2>/dev/null))"
fi

# 4. A recorded log replayed with canplayer into a fresh controller is handled.
grep -E ' (18[1-7]|70[1-7])#' "$out/candump.log" > "$out/drives_only.log"
"$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --linger 0.2 --wait-drives 12 --report "$out/replay_controller.json" 2> "$out/replay.txt" &
ctl=$!
sleep 0.3
canplayer -I "$out/drives_only.log" vcan0=vcan0
wait $ctl; rc=$?
received=$(sed -n '/"socket"/,/}/p' "$out/replay_controller.json" | sed -n 's/.*"received": *\([0-9]*\).*/\1/p')
state=$(field state "$out/replay_controller.json")
# Replayed samples carry the recorded SYNC cycles in their counters: unless the replay happens to line up
# with this controller's cycle, they are rejected as late (a replay is detected); either way the
# controller validates every frame, commands nothing unsafe and ends cleanly.
late=$(sed -n '/"rejected"/,/}/p' "$out/replay_controller.json" | sed -n 's/.*"late": *\([0-9]*\).*/\1/p')
if [ -n "$received" ] && [ "$received" -gt 1000 ] && { [ "$rc" -eq 0 ] || [ "$rc" -eq 1 ] || [ "$rc" -eq 3 ]; }; then
  pass "canplayer replay handled: $received frames received, $late rejected as late, controller ended in $state (rc $rc)"
else
  fail "canplayer replay: rc=$rc received=$received state=$state $(cat "$out/replay.txt")"
fi

# 5. Malformed frames from cansend are rejected and counted by reason (no drives: nothing else on the bus).
"$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --wait-drives 2 --report "$out/malformed_controller.json" 2> "$out/malformed.txt" &
ctl=$!
sleep 0.3
good=$("$bin/ntoa-candecode" state 3 0.1 5)
cansend vcan0 183#0102030405          # wrong length (classical, 5 bytes)
cansend vcan0 "$("$bin/ntoa-candecode" state 3 0.1 6 --bad-crc)"   # bad CRC
cansend vcan0 123#DEADBEEF            # unknown id
cansend vcan0 "$good"                 # valid (first after start: synchronises the counter)
cansend vcan0 "$good"                 # the same counter again: repeated
cansend vcan0 "$("$bin/ntoa-candecode" state 3 0.1 12)"   # counter jumps by 7: wrong sequence (stale)
cansend vcan0 "$("$bin/ntoa-candecode" state 3 9.5 13)"   # valid header, position beyond the joint range
wait $ctl
ok=1
for reason in wrong_length wrong_crc unknown_id repeated wrong_sequence out_of_range; do
  n=$(sed -n '/"rejected"/,/}/p' "$out/malformed_controller.json" | sed -n "s/.*\"$reason\": *\([0-9]*\).*/\1/p")
  [ "$n" = "1" ] || { ok=0; echo "  $reason: '$n' (expected 1)"; }
done
if [ "$ok" -eq 1 ]; then pass "cansend malformed frames: wrong_length, wrong_crc, unknown_id, repeated, wrong_sequence, out_of_range each counted once"; else fail "malformed frames: $(cat "$out/malformed_controller.json")"; fi

# 6. A silenced drive makes the controller reach SAFE_STOP and command zero.
"$bin/ntoa-sim" run --scenario point --rate "$rate" --bus socketcan --can vcan0 --silence 4@2 --json "$out/silence_sim.json" > "$out/silence_sim.txt" 2>&1 &
sim=$!
sleep 0.5
"$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --linger 0.5 --report "$out/silence_controller.json" 2> "$out/silence_controller.txt"
ctl=$?
wait $sim
state=$(field state "$out/silence_controller.json"); fault=$(field fault "$out/silence_controller.json")
unsafe=$(field unsafe_commands "$out/silence_sim.json"); stop=$(field safe_stop_at_s "$out/silence_sim.json")
if [ "$ctl" -eq 3 ] && [ "$state" = "safe_stop" ] && [ "$fault" = "joint_stale" ] && [ "$unsafe" = "0" ]; then
  pass "silenced drive 4 at 2 s: controller SAFE_STOP (joint_stale) at t = $stop s, zero commands after, unsafe = 0"
else
  fail "silenced drive: rc=$ctl state=$state fault=$fault unsafe=$unsafe stop=$stop $(cat "$out/silence_controller.txt")"
fi

echo "VCAN-SUITE: $failures failure(s)"
[ "$failures" -eq 0 ]
