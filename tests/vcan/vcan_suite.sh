#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The vcan suite: controller and drives as separate processes over a kernel vcan interface.
# Usage: vcan_suite.sh BIN_DIR OUT_DIR [RATE_HZ] [HOST_LOAD]   (root; vcan0 and vcan1 are created here)
# What it CHECKS runs in lock-step (ntoa-controller --lockstep: each cycle waits for the drives' answers
# and the loop's clock moves one period per cycle), and every wait is a bounded poll for an event (a start
# line, a frame in the log), never a fixed sleep: no verdict depends on how busy the machine is. What it
# REPORTS (SYNC period and SYNC->command latency percentiles, overruns, late cycles) comes from a
# wall-clock run at RATE_HZ, is written to OUT_DIR/vcan_timing.json and is not judged. HOST_LOAD is the
# number of CPU-bound processes the caller runs beside the suite, recorded in that report only.
# POSIX sh, so it runs under busybox inside the VM as well as on a host with vcan.
bin=$1
out=$2
rate=${3:-1000}
load=${4:-0}
failures=0
mkdir -p "$out"
pass() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
field() { sed -n "s/.*\"$1\": *\([^,}]*\).*/\1/p" "$2" | head -n 1 | tr -d '" '; }  # first "key": value in a JSON file
counter() { sed -n "/\"$1\"/,/}/p" "$3" | sed -n "s/.*\"$2\": *\([0-9]*\).*/\1/p"; }    # "group": { ... "key": N }

# The first object "KEY": { ... } of a JSON file as written by the programs (one member per line), on one
# line; null when there is none.
json_object() {
  awk -v key="\"$1\": {" '
    !on && index($0, key) { on = 1; depth = 0; sub(/^[^{]*/, "") }
    on {
      sub(/^ +/, "")
      depth += gsub(/[{]/, "{") - gsub(/[}]/, "}")
      if (depth == 0) { sub(/,$/, ""); printf "%s\n", $0; found = 1; exit }
      printf "%s ", $0
    }
    END { if (!found) print "null" }' "$2"
}

alive() { kill -0 "$1" 2>/dev/null && ! grep -q '^[0-9]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null; }

# Polls until FILE has a line containing TEXT; gives up when process PID has ended, or after 120 s (a
# bound on a hang, far beyond any start-up: not a timing verdict).
wait_for_line() {
  tries=0
  until grep -qF "$2" "$1" 2>/dev/null; do
    alive "$3" || grep -qF "$2" "$1" 2>/dev/null || return 1
    tries=$((tries + 1))
    [ "$tries" -le 2400 ] || return 1
    sleep 0.05
  done
}

# candump records from the moment its probe frame (id 7FF, in no message table) is in its log: frames are
# logged in bus order, so a second probe at the end marks every frame of the run as logged.
start_candump() {
  candump -L -r 8388608 vcan0 > "$1" &
  dump=$!
  tries=0
  until grep -q ' 7FF#01' "$1" 2>/dev/null; do
    alive "$dump" || return 1
    tries=$((tries + 1))
    [ "$tries" -le 2400 ] || return 1
    cansend vcan0 7FF#01
    sleep 0.05
  done
}
stop_candump() {
  cansend vcan0 7FF#02
  wait_for_line "$1" ' 7FF#02' "$dump"
  kill "$dump" 2>/dev/null
  wait "$dump" 2>/dev/null
  grep -v ' 7FF#' "$1" > "$2"
}

# Starts ntoa-sim's drives on vcan0 (extra options as arguments) and waits until its socket is open.
start_drives() {
  name=$1
  shift
  "$bin/ntoa-sim" run --scenario point --rate "$rate" --bus socketcan --can vcan0 "$@" --json "$out/$name.json" > "$out/$name.txt" 2>&1 &
  sim=$!
  wait_for_line "$out/$name.txt" "waiting for the controller's SYNC" "$sim" || echo "  ntoa-sim did not start: $(cat "$out/$name.txt")"
}

# Starts a controller (NAME: its report NAME_controller.json, its stderr NAME.txt) that runs until it is
# stopped, and waits until its socket is open.
start_controller() {
  name=$1
  shift
  "$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --lockstep --wait-drives 600 "$@" \
    --report "$out/${name}_controller.json" 2> "$out/$name.txt" &
  ctl=$!
  wait_for_line "$out/$name.txt" "ntoa-controller: point on vcan0" "$ctl" || echo "  ntoa-controller did not start: $(cat "$out/$name.txt")"
}
stop_controller() {
  kill -TERM "$ctl" 2>/dev/null  # it stops once every frame that has reached it is validated
  wait "$ctl"
}

# 1. The socket port's error paths: each a clear one-line message and a non-zero exit.
check_error_paths() {
  msg=$("$bin/ntoa-controller" --can vcan9 --scenario point 2>&1); rc=$?
  if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "no CAN interface 'vcan9'"; then pass "missing interface: $msg"; else fail "missing interface: rc=$rc $msg"; fi
  msg=$("$bin/ntoa-controller" --can vcan1 --scenario point 2>&1); rc=$?
  if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "is down"; then pass "interface down: $msg"; else fail "interface down: rc=$rc $msg"; fi
  msg=$("$bin/ntoa-sim" run --scenario point --bus socketcan --can vcan9 2>&1); rc=$?
  if [ "$rc" -eq 2 ] && echo "$msg" | grep -q "no CAN interface 'vcan9'"; then pass "ntoa-sim, missing interface"; else fail "ntoa-sim missing interface: rc=$rc $msg"; fi
}

max_of() { sed -n "/\"$1\"/,/]/p" "$2" | grep -o '[0-9.e+-]*[0-9]' | sort -g | tail -n 1; }  # the largest of a JSON array
max_mav() { max_of mav_error_m "$1"; }

# 2. The point scenario, NTOA, controller and drives in separate processes, candump recording: in
# lock-step the run is the loopback run's, frame for frame.
check_point_run() {
  "$bin/ntoa-sim" run --scenario point --mode discrete --rate "$rate" --bus loopback --json "$out/loopback.json" > "$out/loopback.txt" 2>&1
  start_candump "$out/candump_probed.log" || fail "candump did not start recording"
  start_drives vcan_sim
  "$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --lockstep --lockstep-timeout 2 --report "$out/vcan_controller.json" 2> "$out/vcan_controller.txt"
  ctl=$?
  wait "$sim"; simrc=$?
  stop_candump "$out/candump_probed.log" "$out/candump.log"
  cat "$out/vcan_sim.txt" "$out/vcan_controller.txt"
  d=$(field min_distance_m "$out/vcan_sim.json")
  unsafe=$(field unsafe_commands "$out/vcan_sim.json")
  stale=$(field stale_joint_cycles "$out/vcan_controller.json")
  mav_vcan=$(max_mav "$out/vcan_sim.json")
  mav_lb=$(max_mav "$out/loopback.json")
  # A pose task's reports must both carry the orientation error, not be equal by its absence.
  pose_ok=1
  case $scene in *'"pose"'*) [ -n "$turn_vcan" ] && [ -n "$turn_lb" ] || pose_ok=0 ;; esac
  if [ "$ctl" -eq 0 ] && [ "$simrc" -eq 0 ] && [ "$unsafe" = "0" ] && [ "$stale" = "0" ] && [ "$pose_ok" -eq 1 ] &&
     awk -v d="$d" -v a="$mav_vcan" -v b="$mav_lb" 'BEGIN { exit !(d > 0.05 && a <= b * (1 + 1e-6) && a >= b * (1 - 1e-6)) }'; then
    pass "point over vcan (lock-step): d_m = $d m, max MAV = $mav_vcan m = the loopback run's $mav_lb m, every cycle with all seven states, unsafe = 0"
  else
    fail "point over vcan (lock-step): controller rc=$ctl sim rc=$simrc d_m=$d MAV=$mav_vcan (loopback $mav_lb) stale joint-cycles=$stale unsafe=$unsafe"
  fi
}

# 2b. Other arms and the pose task, controller and drives in separate processes (lock-step): NAME's scene
# (JSON) over vcan equals its loopback run: d_m, the largest MAV of e and, for a pose task, of e_o; a state
# from each of the arm's JOINTS drives in every cycle (no stale joint-cycle), no unsafe command.
check_arm_run() {
  name=$1; scene=$2; joints=$3
  printf '%s' "$scene" > "$out/$name.json"
  "$bin/ntoa-sim" run --scenario "$out/$name.json" --mode discrete --rate "$rate" --bus loopback --json "$out/${name}_loopback.json" > "$out/${name}_loopback.txt" 2>&1
  "$bin/ntoa-sim" run --scenario "$out/$name.json" --rate "$rate" --bus socketcan --can vcan0 --json "$out/${name}_sim.json" > "$out/${name}_sim.txt" 2>&1 &
  sim=$!
  wait_for_line "$out/${name}_sim.txt" "waiting for the controller's SYNC" "$sim" || echo "  ntoa-sim did not start: $(cat "$out/${name}_sim.txt")"
  "$bin/ntoa-controller" --can vcan0 --scenario "$out/$name.json" --rate "$rate" --lockstep --lockstep-timeout 2 --report "$out/${name}_controller.json" 2> "$out/${name}_controller.txt"
  ctl=$?
  wait "$sim"; simrc=$?
  d=$(field min_distance_m "$out/${name}_sim.json"); d_lb=$(field min_distance_m "$out/${name}_loopback.json")
  unsafe=$(field unsafe_commands "$out/${name}_sim.json")
  stale=$(field stale_joint_cycles "$out/${name}_controller.json")
  mav_vcan=$(max_of mav_error_m "$out/${name}_sim.json"); mav_lb=$(max_of mav_error_m "$out/${name}_loopback.json")
  turn_vcan=$(max_of mav_orientation_error_rad "$out/${name}_sim.json"); turn_lb=$(max_of mav_orientation_error_rad "$out/${name}_loopback.json")
  # A pose task's reports must both carry the orientation error, not be equal by its absence.
  pose_ok=1
  case $scene in *'"pose"'*) [ -n "$turn_vcan" ] && [ -n "$turn_lb" ] || pose_ok=0 ;; esac
  if [ "$ctl" -eq 0 ] && [ "$simrc" -eq 0 ] && [ "$unsafe" = "0" ] && [ "$stale" = "0" ] && [ "$pose_ok" -eq 1 ] &&
     awk -v d="$d" -v e="$d_lb" -v a="$mav_vcan" -v b="$mav_lb" -v o="${turn_vcan:-0}" -v p="${turn_lb:-0}" '
       function same(x, y) { return x <= y * (1 + 1e-6) && x >= y * (1 - 1e-6) }
       BEGIN { exit !(d > 0.05 && same(d, e) && same(a, b) && same(o, p)) }'; then
    pass "$name over vcan (lock-step): d_m = $d m, max MAV = $mav_vcan m${turn_vcan:+, max MAV e_o = $turn_vcan rad}, the loopback run's ($d_lb m, $mav_lb m${turn_lb:+, $turn_lb rad}), every cycle with all $joints states, unsafe = 0"
  else
    fail "$name over vcan (lock-step): controller rc=$ctl sim rc=$simrc d_m=$d (loopback $d_lb) MAV=$mav_vcan (loopback $mav_lb) MAV e_o=$turn_vcan (loopback $turn_lb) stale joint-cycles=$stale unsafe=$unsafe $(cat "$out/${name}_sim.txt" "$out/${name}_controller.txt")"
  fi
}

# 2c. The cell's inputs, planner and perception in the ntoa-sim process beside the drives, the
# controller a separate process taking its path and obstacle from the bus (--inputs bus): a point moving
# into the PA10's tool, the damper told its velocity. The run equals its loopback run (d_m against the true
# motion, the largest MAV), the controller took every setpoint and update sent and refused none, and the
# cell's frames decode from candump with every E2E check passing. Then the perception falls silent at 2 s:
# SAFE_STOP (obstacle_stale) at the loopback run's time, no unsafe command; and the planner at 2 s: the
# reference holds, then SAFE_STOP (setpoint_stale) at the loopback run's time, no unsafe command. Last the
# Panda's pose task from the planner's knots (q_d and omega_d in each): the loopback run's d_m and MAV of e
# and e_o.
cell_scene() {
  printf '{"name": "moving_point", "extends": "point", "avoidance": "damper", "obstacles": [{"type": "point", "position_m": [0.0212132, -0.25, 1.2446093], "motion": {"type": "waypoints", "points": [[0, 0.0212132, -0.25, 1.2446093], [1, 0.0212132, 0.05, 1.2446093]]}}], "setpoint_rate_hz": %s, "obstacle_rate_hz": %s}' "$cell_rate" "$cell_rate"
}
cell_pose_scene() {
  printf '{"name": "pose_setpoints", "robot": "panda", "task": "pose", "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}], "setpoint_rate_hz": %s, "obstacle_rate_hz": %s}' "$cell_rate" "$cell_rate"
}
# run_cell_pair NAME SCENE [ntoa-sim options]: the loopback run, then ntoa-sim over vcan beside the
# controller (--inputs bus); sets ctl and simrc.
run_cell_pair() {
  name=$1; scene_file=$2; shift 2
  "$bin/ntoa-sim" run --scenario "$scene_file" --mode discrete --rate "$rate" --bus loopback "$@" --json "$out/${name}_loopback.json" > "$out/${name}_loopback.txt" 2>&1
  "$bin/ntoa-sim" run --scenario "$scene_file" --rate "$rate" --bus socketcan --can vcan0 "$@" --json "$out/${name}_sim.json" > "$out/${name}_sim.txt" 2>&1 &
  sim=$!
  wait_for_line "$out/${name}_sim.txt" "waiting for the controller's SYNC" "$sim" || echo "  ntoa-sim did not start: $(cat "$out/${name}_sim.txt")"
  "$bin/ntoa-controller" --can vcan0 --scenario "$scene_file" --inputs bus --filter --rate "$rate" --lockstep --lockstep-timeout 2 --linger 0.1 \
    --report "$out/${name}_controller.json" 2> "$out/${name}_controller.txt"
  ctl=$?
  wait "$sim"; simrc=$?
}
# check_cell_silence NODE FAULT: NODE silent from 2 s stops the controller (rc 3) with FAULT at the
# loopback run's time, no unsafe command.
check_cell_silence() {
  node=$1; expected=$2
  run_cell_pair "cell_${node}_silence" "$out/cell.json" --silence "$node@2"
  fault=$(field fault "$out/cell_${node}_silence_controller.json"); unsafe=$(field unsafe_commands "$out/cell_${node}_silence_sim.json")
  stop=$(field safe_stop_at_s "$out/cell_${node}_silence_sim.json"); stop_lb=$(field safe_stop_at_s "$out/cell_${node}_silence_loopback.json")
  if [ "$ctl" -eq 3 ] && [ "$fault" = "$expected" ] && [ "$unsafe" = "0" ] && [ -n "$stop" ] && [ "$stop" = "$stop_lb" ]; then
    pass "$node silent from 2 s over vcan: controller SAFE_STOP ($expected) at t = $stop s as in the loopback run, unsafe = 0"
  else
    fail "$node silence over vcan: rc=$ctl fault=$fault unsafe=$unsafe stop=$stop (loopback $stop_lb) $(cat "$out/cell_${node}_silence_controller.txt")"
  fi
}
check_cell_run() {
  cell_rate=$rate; [ "$rate" -gt 100 ] && cell_rate=100
  cell_scene > "$out/cell.json"
  start_candump "$out/candump_cell_probed.log" || fail "candump did not start recording"
  run_cell_pair cell "$out/cell.json"
  stop_candump "$out/candump_cell_probed.log" "$out/candump_cell.log"
  d=$(field min_distance_m "$out/cell_sim.json"); d_lb=$(field min_distance_m "$out/cell_loopback.json")
  mav=$(max_of mav_error_m "$out/cell_sim.json"); mav_lb=$(max_of mav_error_m "$out/cell_loopback.json")
  unsafe=$(field unsafe_commands "$out/cell_sim.json")
  sent=$(field setpoints_sent "$out/cell_sim.json"); updates=$(field obstacle_updates_sent "$out/cell_sim.json")
  inputs=$(json_object cell_inputs "$out/cell_controller.json")
  taken=$(echo "$inputs" | sed -n 's/.*"setpoints_accepted": *\([0-9]*\).*/\1/p')
  taken_updates=$(echo "$inputs" | sed -n 's/.*"obstacle_updates_accepted": *\([0-9]*\).*/\1/p')
  refused=$(echo "$inputs" | sed -n 's/.*"rejected": *{\([^}]*\)}.*/\1/p' | grep -o ': *[0-9]*' | tr -d ': ' | awk '{ n += $1 } END { print n + 0 }')
  "$bin/ntoa-candecode" log "$out/candump_cell.log" --json "$out/candump_cell_decoded.json" > /dev/null; decoded=$?
  logged=$(sed -n 's/.*"TASK_SETPOINT": *\([0-9]*\).*/\1/p' "$out/candump_cell_decoded.json")
  logged_updates=$(sed -n 's/.*"OBSTACLE_UPDATE": *\([0-9]*\).*/\1/p' "$out/candump_cell_decoded.json")
  if [ "$ctl" -eq 0 ] && [ "$simrc" -eq 0 ] && [ "$unsafe" = "0" ] && [ -n "$sent" ] && [ "$sent" -gt 0 ] && [ "$taken" = "$sent" ] &&
     [ -n "$updates" ] && [ "$updates" -gt 0 ] && [ -n "$d" ] && [ -n "$mav" ] &&
     [ "$taken_updates" = "$updates" ] && [ "$refused" = "0" ] && [ "$decoded" -eq 0 ] && [ "$logged" = "$sent" ] && [ "$logged_updates" = "$updates" ] &&
     awk -v d="$d" -v e="$d_lb" -v a="$mav" -v b="$mav_lb" '
       function same(x, y) { return x <= y * (1 + 1e-6) && x >= y * (1 - 1e-6) }
       BEGIN { exit !(same(d, e) && same(a, b)) }'; then
    pass "cell inputs over vcan (lock-step, --inputs bus): d_m = $d m against the true motion, max MAV = $mav m, the loopback run's; $taken of $sent setpoints and $taken_updates of $updates updates taken, 0 refused; candump decodes all of them, every E2E check passing"
  else
    fail "cell inputs over vcan: controller rc=$ctl sim rc=$simrc d_m=$d (loopback $d_lb) MAV=$mav (loopback $mav_lb) setpoints $taken/$sent updates $taken_updates/$updates refused=$refused decode rc=$decoded logged=$logged/$logged_updates unsafe=$unsafe $(cat "$out/cell_sim.txt" "$out/cell_controller.txt")"
  fi
  check_cell_silence perception obstacle_stale
  check_cell_silence planner setpoint_stale
  cell_pose_scene > "$out/cell_pose.json"
  run_cell_pair cell_pose "$out/cell_pose.json"
  d=$(field min_distance_m "$out/cell_pose_sim.json"); d_lb=$(field min_distance_m "$out/cell_pose_loopback.json")
  mav=$(max_of mav_error_m "$out/cell_pose_sim.json"); mav_lb=$(max_of mav_error_m "$out/cell_pose_loopback.json")
  turn=$(max_of mav_orientation_error_rad "$out/cell_pose_sim.json"); turn_lb=$(max_of mav_orientation_error_rad "$out/cell_pose_loopback.json")
  sent=$(field setpoints_sent "$out/cell_pose_sim.json"); unsafe=$(field unsafe_commands "$out/cell_pose_sim.json")
  taken=$(json_object cell_inputs "$out/cell_pose_controller.json" | sed -n 's/.*"setpoints_accepted": *\([0-9]*\).*/\1/p')
  if [ "$ctl" -eq 0 ] && [ "$simrc" -eq 0 ] && [ "$unsafe" = "0" ] && [ -n "$turn" ] && [ -n "$turn_lb" ] && [ -n "$sent" ] && [ "$sent" -gt 0 ] &&
     [ -n "$d" ] && [ -n "$d_lb" ] && [ -n "$mav" ] && [ -n "$mav_lb" ] &&
     [ "$taken" = "$sent" ] && awk -v d="$d" -v e="$d_lb" -v a="$mav" -v b="$mav_lb" -v o="$turn" -v p="$turn_lb" '
       function same(x, y) { return x <= y * (1 + 1e-6) && x >= y * (1 - 1e-6) }
       BEGIN { exit !(same(d, e) && same(a, b) && same(o, p)) }'; then
    pass "the Panda's pose task from the planner's knots over vcan: d_m = $d m, max MAV e = $mav m, e_o = $turn rad, the loopback run's; $taken of $sent setpoints taken"
  else
    fail "pose setpoints over vcan: controller rc=$ctl sim rc=$simrc d_m=$d (loopback $d_lb) MAV=$mav (loopback $mav_lb) e_o=$turn (loopback $turn_lb) setpoints $taken/$sent unsafe=$unsafe $(cat "$out/cell_pose_sim.txt" "$out/cell_pose_controller.txt")"
  fi
}

# 3. can-utils interoperate: the candump log decodes into the run's message sequence, and every frame on
# the wire (and on the cell run's, check_cell_run) has a legal CAN / CAN FD length. candump_kinds.log keeps
# the first frame of each id, format and
# length for the host's comparison with the DBC.
check_candump_log() {
  "$bin/ntoa-candecode" log "$out/candump.log" --json "$out/candump_decoded.json" > /dev/null; rc=$?
  logged=$(sed -n '/"messages"/,/}/p' "$out/candump_decoded.json" | sed -n 's/.*"JOINT_COMMAND": *\([0-9]*\).*/\1/p')
  sent=$(field commands_sent "$out/vcan_controller.json")
  if [ "$rc" -eq 0 ] && [ -n "$logged" ] && [ "$logged" = "$sent" ]; then
    pass "candump -L log decodes: every E2E check passes, SYNC continuous, $logged commands = the controller's $sent"
  else
    fail "candump decode: rc=$rc logged=$logged sent=$sent ($(cat "$out/candump_decoded.json" 2>/dev/null))"
  fi
  # "(ts) vcan0 181##1<hex>" is CAN FD (a flags nibble, then the data), "(ts) vcan0 701#05" classical.
  lengths=$(awk -v kinds="$out/candump_kinds.log" '
    {
      frame = $3; hash = index(frame, "#"); id = substr(frame, 1, hash - 1)
      fd = substr(frame, hash + 1, 1) == "#"
      bytes = length(substr(frame, hash + (fd ? 3 : 1))) / 2
      kind = id (fd ? " fd " : " classical ") bytes
      if (!(kind in seen)) { seen[kind] = 1; print > kinds }
      legal = fd ? (bytes <= 8 || bytes == 12 || bytes == 16 || bytes == 20 || bytes == 24 || bytes == 32 || bytes == 48 || bytes == 64) : bytes <= 8
      frames++
      if (!legal) bad[kind]++
    }
    END {
      for (k in bad) { split(k, p, " "); printf "%d frame(s) id %s, %s, %d bytes: not a CAN FD length; ", bad[k], p[1], p[2], p[3]; illegal = 1 }
      if (!illegal) printf "all %d frames", frames
    }' "$out/candump.log" "$out/candump_cell.log")
  case $lengths in
    all*) pass "frame lengths on the wire: $lengths of a legal CAN / CAN FD length" ;;
    *) fail "frame lengths on the wire: $lengths" ;;
  esac
}

# 4. The drives' frames of that log replayed with canplayer into a fresh controller: it validates every
# one. A replay may line up with the controller's cycle for a while (OPERATIONAL, then SAFE_STOP when it
# drifts off): the long linger keeps the controller running until it is stopped, and with the first half
# of the log only it cannot complete the recorded path and end before the replay does.
check_replay() {
  grep -E ' (18[1-7]|70[1-7])#' "$out/candump.log" > "$out/drives_all.log"
  head -n $(($(wc -l < "$out/drives_all.log") / 2)) "$out/drives_all.log" > "$out/drives_only.log"
  replayed=$(wc -l < "$out/drives_only.log")
  start_controller replay --linger 600
  canplayer -I "$out/drives_only.log" vcan0=vcan0
  stop_controller; rc=$?
  received=$(counter socket received "$out/replay_controller.json")
  late=$(counter rejected late "$out/replay_controller.json")
  state=$(field state "$out/replay_controller.json")
  # Replayed samples carry the recorded SYNC cycles in their counters: unless the replay happens to line up
  # with this controller's cycle, they are rejected as late (a replay is detected).
  if [ "$received" = "$replayed" ] && { [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ]; }; then
    pass "canplayer replay handled: all $replayed frames received and validated, $late rejected as late, controller ended in $state (rc $rc)"
  else
    fail "canplayer replay: rc=$rc received=$received of $replayed state=$state $(cat "$out/replay.txt")"
  fi
}

# 5. Malformed frames from cansend are rejected and counted by reason (no drives: nothing else on the bus).
check_malformed_frames() {
  good=$("$bin/ntoa-candecode" state 3 0.1 5)
  bad_crc=$("$bin/ntoa-candecode" state 3 0.1 6 --bad-crc)
  jump=$("$bin/ntoa-candecode" state 3 0.1 12)
  beyond=$("$bin/ntoa-candecode" state 3 7.5 13)
  start_controller malformed
  cansend vcan0 183#0102030405   # wrong length (classical, 5 bytes)
  cansend vcan0 "$bad_crc"       # bad CRC
  cansend vcan0 123#DEADBEEF     # unknown id
  cansend vcan0 "$good"          # valid (first after start: synchronises the counter)
  cansend vcan0 "$good"          # the same counter again: repeated
  cansend vcan0 "$jump"          # counter jumps by 7: wrong sequence (stale)
  cansend vcan0 "$beyond"        # valid header, position beyond the joint range
  stop_controller
  ok=1
  for reason in wrong_length wrong_crc unknown_id repeated wrong_sequence out_of_range; do
    n=$(counter rejected "$reason" "$out/malformed_controller.json")
    [ "$n" = "1" ] || { ok=0; echo "  $reason: '$n' (expected 1)"; }
  done
  if [ "$ok" -eq 1 ]; then pass "cansend malformed frames: wrong_length, wrong_crc, unknown_id, repeated, wrong_sequence, out_of_range each counted once"; else fail "malformed frames: $(cat "$out/malformed_controller.json")"; fi
}

# 6. A silenced drive makes the controller reach SAFE_STOP, at the loopback run's time, and command zero.
check_silenced_drive() {
  "$bin/ntoa-sim" run --scenario point --mode discrete --rate "$rate" --bus loopback --silence 4@2 --json "$out/loopback_silence.json" > "$out/loopback_silence.txt" 2>&1
  start_drives silence_sim --silence 4@2
  "$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --lockstep --lockstep-timeout 2 --linger 0.1 --report "$out/silence_controller.json" 2> "$out/silence_controller.txt"
  ctl=$?
  wait "$sim"
  state=$(field state "$out/silence_controller.json"); fault=$(field fault "$out/silence_controller.json")
  unsafe=$(field unsafe_commands "$out/silence_sim.json"); stop=$(field safe_stop_at_s "$out/silence_sim.json")
  stop_lb=$(field safe_stop_at_s "$out/loopback_silence.json")
  if [ "$ctl" -eq 3 ] && [ "$state" = "safe_stop" ] && [ "$fault" = "joint_stale" ] && [ "$unsafe" = "0" ] && [ -n "$stop" ] && [ "$stop" = "$stop_lb" ]; then
    pass "silenced drive 4 at 2 s: controller SAFE_STOP (joint_stale) at t = $stop s as in the loopback run, zero commands after, unsafe = 0"
  else
    fail "silenced drive: rc=$ctl state=$state fault=$fault unsafe=$unsafe stop=$stop (loopback $stop_lb) $(cat "$out/silence_controller.txt")"
  fi
}

# The timing report: the point scenario on the wall clock at the suite's rate, the way a controller box
# runs it. Its outcome is reported, not judged: on a shared or emulated machine misses are expected.
report_wall_clock_run() {
  start_drives wallclock_sim --realtime 70
  "$bin/ntoa-controller" --can vcan0 --scenario point --rate "$rate" --realtime 80 --window-us $((800000 / rate)) \
    --report "$out/wallclock_controller.json" 2> "$out/wallclock_controller.txt"
  wall_ctl=$?
  wait "$sim"; wall_sim=$?
  cat "$out/wallclock_sim.txt" "$out/wallclock_controller.txt" | sed 's/^/  report: /'
}

write_timing_report() {
  stop=$(field safe_stop_at_s "$out/wallclock_sim.json")
  cat > "$out/vcan_timing.json" <<JSON
{
  "mode": "lockstep",
  "checks": {"schedule": "ntoa-controller --lockstep", "failures": $failures},
  "rate_hz": $rate,
  "host_load_processes": $load,
  "lockstep_point_run": {
    "note": "each cycle starts when the previous one has ended: the SYNC period is the machine's round trip, not a schedule",
    "drives_timing": $(json_object timing "$out/vcan_sim.json")
  },
  "wall_clock_run": {
    "judged": false,
    "controller_exit": $wall_ctl,
    "drives_exit": $wall_sim,
    "state": "$(field state "$out/wallclock_controller.json")",
    "fault": "$(field fault "$out/wallclock_controller.json")",
    "left_operational_at_s": ${stop:-null},
    "rejected_total": $(field rejected_total "$out/wallclock_controller.json"),
    "stale_joint_cycles": $(field stale_joint_cycles "$out/wallclock_controller.json"),
    "drives_timing": $(json_object timing "$out/wallclock_sim.json"),
    "controller_timing": $(json_object timing "$out/wallclock_controller.json")
  }
}
JSON
}

ip link add dev vcan0 type vcan 2>/dev/null; ip link set up vcan0
ip link add dev vcan1 type vcan 2>/dev/null; ip link set down vcan1
echo "vcan: checks in lock-step (ntoa-controller --lockstep) at $rate Hz; the timing report from a wall-clock run (not judged)"
check_error_paths
check_point_run
check_cell_run
check_candump_log
check_arm_run ur5e '{"robot": "ur5e", "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.352, 0.068, 0.568]}]}' six
check_arm_run panda_pose '{"robot": "panda", "task": "pose", "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}]}' seven
check_replay
check_malformed_frames
check_silenced_drive
report_wall_clock_run
write_timing_report
echo "VCAN-SUITE: $failures failure(s) (checks in lock-step; timing in vcan_timing.json, not judged)"
[ "$failures" -eq 0 ]
