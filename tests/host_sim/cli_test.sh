#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ntoa-sim's command line as a user meets it: bad input exits 2 with one line naming the problem (before
# any run), --help works on every subcommand, --json - is pure JSON, runs that end badly exit 1 with their
# outcome, limits are enforced, fault seeds change the faults, scenario-file rules hold.
# Usage: cli_test.sh <ntoa-sim> <scenario folder>; NTOA_RUNNER (e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu")
# runs a cross-built ntoa-sim.
set -u
sim=$1
dir=$2
# shellcheck source=check_lib.sh
. "$(dirname "$0")/check_lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2086  # NTOA_RUNNER is a command line
run_sim() { ${NTOA_RUNNER:-} "$sim" "$@"; }
expect_error() { local pattern=$1; shift; expect_usage_error "$pattern" "$sim" "$@"; }
expect_error "A subcommand is required"
expect_error "unknown command 'fly' (run, reproduce)" fly
expect_error "not expected: 3 --speed" run --scenario point --speed 3
expect_error "--scenario is required" run
expect_error "--scheme: 'pid' is not one of mvn|lee-buss|ntoa" run --scenario point --scheme pid
expect_error "--noise: 'pink' is not one of" run --scenario point --noise pink
expect_error "--mode: 'hybrid' is not one of continuous|discrete" run --scenario point --mode hybrid
expect_error "--kp: -5 is not >= 0" run --scenario point --kp -5
expect_error "--kp: 'ten' is not a finite number" run --scenario point --kp ten
expect_error "--kp: 'nan' is not a finite number" run --scenario point --kp nan
expect_error "--kp: needs a value, got the option '--ki'" run --scenario point --kp --ki 5
expect_error "--kp: At Most 1 required but received 2" run --scenario point --kp 1 --kp 2
# A run shorter than a recorded interval or a control period would report nothing: refused.
echo '{"name": "blink", "path": {"duration_s": 1e-9}}' > "$tmp/blink.json"
expect_error "path.duration_s: 1e-09 s is shorter than the recording interval of 0.001 s" run --scenario "$tmp/blink.json"
echo '{"name": "blink", "path": {"duration_s": 0.05}}' > "$tmp/short.json"
expect_error "path.duration_s: 0.05 s is shorter than one control period (0.1 s at --rate 10)" run --scenario "$tmp/short.json" --mode discrete --rate 10
# The discrete CSV has a row per step, none skipped by the recording's rounding: 10 s at 1 kHz is 10,001 rows.
echo '{"name": "ten", "path": {"duration_s": 10}}' > "$tmp/ten.json"
if run_sim run --scenario "$tmp/ten.json" --mode discrete --csv "$tmp/ten.csv" > /dev/null 2>&1 &&
   python3 - "$tmp/ten.csv" <<'PY'
import csv, sys
t = [float(row["t_s"]) for row in csv.DictReader(open(sys.argv[1]))]
assert len(t) == 10001 and t[-1] == 10.0, (len(t), t[-1])
assert max(b - a for a, b in zip(t, t[1:])) < 1.5e-3, "a step's row is missing"
PY
then pass "discrete CSV: 10,001 rows for 10 s at 1 kHz"; else fail "discrete CSV rows"; fi
# On a fault-free loopback bus no listening node loses a frame: queue_overflows 0 of every frame sent.
if run_sim run --scenario "$dir/short_point.json" --bus loopback --json - 2>/dev/null |
   python3 -c "import json,sys; r=json.load(sys.stdin); assert r['queue_overflows'] == 0 and r['frames_sent'] > 10000, r"; then
  pass "loopback: no receive queue overflows"
else
  fail "loopback: receive queue overflows on a fault-free bus"
fi
# A gain the scheme does not read is refused, not dropped.
expect_error "--kp: --scheme mvn has no error feedback" run --scenario point --scheme mvn --kp 5 --kappa 2
expect_error "--ki: --scheme lee-buss has no error feedback" run --scenario point --scheme lee-buss --ki 5
expect_error "--kappa: --scheme mvn has no escape term" run --scenario point --scheme mvn --kappa 2
expect_error "--kappa: --avoidance damper replaces the escape term" run --scenario point --avoidance damper --kappa 2
expect_error "--rate: 0 is not in \[1, 100000\]" run --scenario point --mode discrete --rate 0
expect_error "--rate: 1e9 is not in \[1, 100000\]" run --scenario point --mode discrete --rate 1e9
expect_error "--rate applies to --mode discrete only" run --scenario point --rate 500
expect_error "--seed: '-3' is not a non-negative integer" run --scenario point --noise random --seed -3
expect_error "--scalar: 'half' is not one of double|float|fixed" run --scenario point --mode discrete --scalar half
expect_error "--scalar float|fixed needs --mode discrete" run --scenario point --scalar fixed
expect_error "--json: 1 required" run --scenario point --json
expect_error "--json: cannot write into '/nonexistent'" run --scenario point --json /nonexistent/run.json
expect_error "out.txt' does not end in .png" run --scenario point --plot "$tmp/out.txt"
expect_error "cannot open scenario file" run --scenario "$dir/does_not_exist.json"
expect_error "is not valid JSON" run --scenario "$dir/malformed.json"
# A number JSON cannot hold names its field.
echo '{"name": "big", "path": {"duration_s": 2, "radius_m": 1e400}}' > "$tmp/overflow.json"
expect_error "is not valid JSON at path.radius_m: .*number overflow" run --scenario "$tmp/overflow.json"
echo '{"name": "big", "obstacles": [{"type": "point", "position_m": [0, 1e999, 0]}]}' > "$tmp/overflow_array.json"
expect_error "is not valid JSON at obstacles\[0\].position_m\[1\]: " run --scenario "$tmp/overflow_array.json"
# An obstacle inside the arm at the start is refused in either avoidance mode.
echo '{"name": "inside", "obstacles": [{"type": "sphere", "position_m": [0, 0, 0.2], "radius_m": 0.1}]}' > "$tmp/inside.json"
expect_error "obstacles\[0\]: link 1 starts inside it" run --scenario "$tmp/inside.json"
expect_error "obstacles\[0\]: link 1 starts inside it" run --scenario "$tmp/inside.json" --avoidance damper
# A start outside the joint limits names the joint.
echo '{"name": "bent", "theta0_rad": [0, -0.785398, 0, 9, 0, -0.785398, 0]}' > "$tmp/bent.json"
expect_error "theta0_rad\[3\]: 9 rad is outside joint 4's limits \[" run --scenario "$tmp/bent.json"
# An obstacle no finite distance reaches is refused, not reported as no obstacle.
echo '{"name": "far", "obstacles": [{"type": "point", "position_m": [0, 1e200, 0]}]}' > "$tmp/far.json"
expect_error "obstacles\[0\]: a coordinate beyond 100 m of the base" run --scenario "$tmp/far.json"
expect_error "escape: d1_m must be greater than d2_m" run --scenario "$dir/bad_thresholds.json"
expect_error "outside the workspace" run --scenario "$dir/outside_workspace.json"
expect_error "obstacles\[0\].position_m: expected an array of 3 numbers" run --scenario "$dir/bad_vector.json"
expect_error "unknown field 'speed'" run --scenario "$dir/unknown_field.json"
# A key with a newline in it (found by fuzz.scenario) is quoted escaped, so the error stays one line.
printf '{"ext\\nds": "point"}' > "$tmp/newline_key.json"
expect_error "unknown field 'ext.x0ads'" run --scenario "$tmp/newline_key.json"
expect_error "path.duration_s: must be at most 600 s" run --scenario "$dir/too_long.json"
expect_error "tool_length_m: applies to the pa10 only" run --scenario "$dir/iiwa_with_tool.json"
expect_error "noise: describes several noises" run --scenario "$dir/two_noises.json"
expect_error "--bus: 'usb' is not one of direct|loopback|socketcan" run --scenario point --bus usb
expect_error "--bus loopback needs --mode discrete" run --scenario point --bus loopback --mode continuous
expect_error "--drop needs --bus loopback" run --scenario point --mode discrete --drop 0.1
expect_error "--corrupt: 1.5 is not in \[0, 1\]" run --scenario point --bus loopback --corrupt 1.5
expect_error "add up to more than 1" run --scenario point --bus loopback --drop 0.6 --duplicate 0.6
expect_error "--silence: expects JOINT@T" run --scenario point --bus loopback --silence 10@1
expect_error "--silence: joint 9, but the arm has 7 joints" run --scenario point --bus loopback --silence 9@1
# The cell's inputs: moving obstacles, the planner's and the perception's rates, their silences.
moving=pa10_moving_point
expect_error "--silence: expects JOINT@T, planner@T or perception@T" run --scenario "$moving" --bus loopback --silence robot@1
expect_error "--silence planner@T: needs the scenario's setpoint_rate_hz and a --bus" run --scenario point --bus loopback --silence planner@1
expect_error "--silence perception@T: needs the scenario's obstacle_rate_hz and a --bus" run --scenario point --bus loopback --silence perception@1
expect_error "obstacles: a moving obstacle needs --mode discrete" run --scenario "$moving"
expect_error "--fault-streams: 'plc' is not one of all|drives|cell" run --scenario "$moving" --bus loopback --fault-streams plc
expect_error "--fault-streams needs --bus loopback" run --scenario "$moving" --mode discrete --fault-streams cell
expect_error "--silence needs --bus loopback or socketcan" run --scenario "$moving" --mode discrete --silence planner@1
expect_error "setpoint_rate_hz: faster than the control rate" run --scenario "$moving" --bus loopback --rate 80
echo '{"extends": "point", "setpoint_rate_hz": 200}' > "$tmp/fast_planner.json"
expect_error "setpoint_rate_hz: 200 is not in \[50, 100\] Hz" run --scenario "$tmp/fast_planner.json"
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1]}, {"type": "point", "position_m": [0, 1, 1]}], "obstacle_rate_hz": 100}' > "$tmp/busy_perception.json"
expect_error "obstacle_rate_hz: 2 perceived obstacles at 100 Hz are 200 updates/s, beyond the bus budget of 100/s" run --scenario "$tmp/busy_perception.json"
# A fixture ("perceived": false) is not reported, so it takes no bus budget; a moving one must be perceived.
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1]}, {"type": "point", "position_m": [0, 1, 1], "perceived": false}], "obstacle_rate_hz": 100, "setpoint_rate_hz": 100}' > "$tmp/fixture.json"
echo '{"extends": "point", "obstacle_rate_hz": 100}' > "$tmp/perception_only.json"
expect_error "obstacle_rate_hz: needs setpoint_rate_hz on a bus" run --scenario "$tmp/perception_only.json" --bus loopback
if run_sim run --scenario "$tmp/fixture.json" --bus loopback > "$tmp/fixture.txt" 2>&1; then pass "a fixture beside a perceived obstacle runs at 100 updates/s"
else fail "fixture run: $(cat "$tmp/fixture.txt")"; fi
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1], "perceived": false, "motion": {"type": "linear", "velocity_mps": [0, 0.1, 0]}}]}' > "$tmp/unseen_mover.json"
expect_error "obstacles\[0\].perceived: a moving obstacle is known only from the perception (false is for a fixture)" run --scenario "$tmp/unseen_mover.json"
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1], "perceived": 0}]}' > "$tmp/perceived_number.json"
expect_error "obstacles\[0\].perceived: expected true or false" run --scenario "$tmp/perceived_number.json"
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1], "motion": {"type": "spiral"}}]}' > "$tmp/spiral.json"
expect_error "obstacles\[0\].motion.type: unknown motion 'spiral' (linear, waypoints)" run --scenario "$tmp/spiral.json"
echo '{"extends": "point", "obstacles": [{"type": "point", "position_m": [1, 0, 1], "motion": {"type": "waypoints", "points": [[1, 1, 0, 1], [0.5, 1, 0, 1]]}}]}' > "$tmp/backwards.json"
expect_error "obstacles\[0\].motion.points\[1\]: times must be >= 0 and increasing" run --scenario "$tmp/backwards.json"
echo '{"extends": "point", "obstacles": [{"type": "sphere", "position_m": [1, 0, 1], "radius_m": 0.1, "motion": {"type": "linear", "velocity_mps": [6, 0, 0]}}]}' > "$tmp/bullet.json"
expect_error "obstacles\[0\].motion.velocity_mps: faster than 5 m/s" run --scenario "$tmp/bullet.json"
echo '{"extends": "point", "obstacles": [{"type": "capsule", "a_m": [1, 0, 1], "b_m": [1, 0, 1.2], "radius_m": 3}]}' > "$tmp/huge.json"
expect_error "obstacles\[0\].radius_m: must be in (0, 2\] m" run --scenario "$tmp/huge.json"
expect_error "--silence: expects JOINT@T" run --scenario point --bus loopback --silence 3
expect_error "--lag: -1 is not >= 0" run --scenario point --bus loopback --lag -1
expect_error "--fault-seed: 'x' is not a non-negative integer" run --scenario point --bus loopback --fault-seed x
[ ! -e "$tmp/out.txt" ] && [ ! -e "$tmp/run.json" ] && pass "nothing written on bad input" || fail "a file was written on bad input"

# --help on the program and on each subcommand.
for cmd in "" run reproduce; do
  # shellcheck disable=SC2086
  out=$(run_sim $cmd --help 2>&1); rc=$?
  if [ "$rc" -eq 0 ] && grep -q "Usage: ntoa-sim" <<<"$out"; then pass "ntoa-sim $cmd --help"; else fail "ntoa-sim $cmd --help: rc=$rc $out"; fi
done

# --json - is JSON and nothing else; the summary goes to stderr.
run_sim run --scenario point --json - > "$tmp/stdout.json" 2> "$tmp/stderr.txt"; rc=$?
if [ "$rc" -eq 0 ] && python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["outcome"] == "ok"' "$tmp/stdout.json" \
   && grep -q "outcome ok" "$tmp/stderr.txt"; then
  pass "--json - writes only JSON to stdout, the summary to stderr"
else
  fail "--json -: rc=$rc stdout: $(head -c 300 "$tmp/stdout.json") stderr: $(cat "$tmp/stderr.txt")"
fi

# Runs that end badly exit 1 and say how; an obstacle-free run reports no distance.
expect_outcome() {
  local want_rc=$1 outcome=$2 extra=$3; shift 3
  local out rc
  out=$(run_sim "$@" --json "$tmp/outcome.json" 2>&1); rc=$?
  if [ "$rc" -eq "$want_rc" ] && grep -q "outcome $outcome" <<<"$out" && grep -q "\"outcome\": \"$outcome\"" "$tmp/outcome.json" \
     && grep -q -- "$extra" <<<"$out"; then
    pass "outcome $outcome, exit $rc: ntoa-sim $*"
  else
    fail "ntoa-sim $*: rc=$rc (wanted $want_rc, outcome $outcome, '$extra'): $out"
  fi
}
expect_outcome 1 contact "min d_m = 0.0000 m" run --scenario "$dir/obstacle_on_path.json"
expect_outcome 1 safety_violation "first during \[4.7" run --scenario point --scheme mvn
expect_outcome 1 safe_stop "fault setpoint_stale" run --scenario pa10_moving_point --bus loopback --silence planner@2
expect_outcome 1 safe_stop "fault obstacle_stale" run --scenario pa10_moving_point --bus loopback --silence perception@2
expect_outcome 1 safety_violation "min d_m = 0.0015 m" run --scenario pa10_moving_point --bus loopback --avoidance escape
expect_outcome 1 safe_stop "over \[0, 0.01" run --scenario point --bus loopback --silence 3@0.011
expect_outcome 0 ok "min d_m = none" run --scenario "$dir/no_obstacle.json"
if grep -q '"min_distance_m": null' "$tmp/outcome.json"; then pass "no obstacle: min_distance_m is null"; else fail "no obstacle: $(grep min_distance "$tmp/outcome.json")"; fi
expect_outcome 1 diverged "error diverged" run --scenario point --scheme lee-buss --noise constant
expect_outcome 1 joint_limits "a joint left its limits" run --scenario "$dir/iiwa_to_its_limits.json"
# The joint-limit term (on in scenario files): the iiwa pushed by kappa = 3 towards its limits stays inside
# them and still tracks; off, the same run leaves them.
expect_outcome 0 ok "final |e| = [0-9.]*e-1[0-9] m" run --scenario "$dir/iiwa_elbow_kappa3.json"
if python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["joint_limits"] and 0 < d["joint_limit_margin_min_rad"] < 1e-3' "$tmp/outcome.json"; then
  pass "joint-limit term: on by default in a file, the closest joint within 1 mrad of its limit and inside it"
else
  fail "joint-limit term: $(grep joint_limit "$tmp/outcome.json")"
fi
expect_outcome 0 ok "outcome ok" run --scenario "$dir/iiwa_elbow_kappa3.json" --mode discrete --scalar fixed
expect_outcome 1 joint_limits "a joint left its limits at t = 4.4" run --scenario "$dir/iiwa_elbow_kappa3.json" --joint-limits off

# Other arms and the pose task: the Panda holds its tool's orientation (JSON mav_orientation_error_rad), the
# 6-joint UR5e writes 6 joint columns and runs over the loopback bus; SocketCAN runs of it and a pose task
# without a null space are refused by field.
expect_outcome 0 ok "panda pose task: MAV e_o = \[[0-9.]*e-1[0-9]" run --scenario panda_pose_point
if python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["task"] == "pose" and d["joints"] == 7 and max(d["mav_orientation_error_rad"]) < 1e-9 and len(d["start_position_m"]) == 3' "$tmp/outcome.json"; then
  pass "pose task JSON: task, joints, start_position_m and mav_orientation_error_rad"
else
  fail "pose task JSON: $(head -c 600 "$tmp/outcome.json")"
fi
expect_outcome 1 safety_violation "closer than the safety distance" run --scenario panda_pose_point --scheme mvn
run_sim run --scenario ur5e_position_elbow --csv "$tmp/ur5e.csv" >/dev/null 2>&1
header=$(head -1 "$tmp/ur5e.csv")
if grep -q ",theta6_rad,link1a_x_m" <<<"$header" && ! grep -q "theta7" <<<"$header" && grep -q "link6b_z_m" <<<"$header"; then
  pass "UR5e CSV: 6 joint and 6 link columns"
else
  fail "UR5e CSV header: $header"
fi
printf '{"robot": "ur5e", "theta0_rad": [0, 0, 0, 0, 0, 0, 0]}' > "$tmp/ur5e_seven.json"
expect_error "theta0_rad: expected 6 numbers (one per joint of the robot)" run --scenario "$tmp/ur5e_seven.json"
printf '{"robot": "kr6"}' > "$tmp/kr6.json"
expect_error 'robot: expected "pa10", "iiwa14", "panda", "ur5e" or a robot object' run --scenario "$tmp/kr6.json"
printf '{"robot": "ur5e", "task": "pose", "path": {"radius_m": 0.1}}' > "$tmp/ur5e_pose.json"
expect_error "task: a pose task on the ur5e (6 joints) leaves no null space for the escape" run --scenario "$tmp/ur5e_pose.json"
expect_outcome 0 ok "ur5e pose task: MAV e_o" run --scenario "$tmp/ur5e_pose.json" --scheme mvn
# The damper mode: bad parameters, a start inside the safe distance and a period too long for
# the damper are refused naming the field; a discrete run reports its verdicts and its margin.
expect_error "--avoidance: 'sideways' is not one of escape|damper" run --scenario point --avoidance sideways
printf '{"extends": "point", "avoidance": "damper", "damper": {"xi": 0}}' > "$tmp/damper_xi.json"
expect_error "damper.xi: must be > 0" run --scenario "$tmp/damper_xi.json"
printf '{"extends": "point", "avoidance": "damper", "damper": {"influence_m": 0.05, "safe_m": 0.05}}' > "$tmp/damper_influence.json"
expect_error "damper.influence_m: must be greater than damper.safe_m" run --scenario "$tmp/damper_influence.json"
printf '{"extends": "point", "avoidance": "damper", "damper": {"safe_m": 0.4, "influence_m": 0.6}}' > "$tmp/damper_start.json"
expect_error "damper.safe_m: the start configuration is 0.[0-9]* m closer than the safe distance 0.4 m" run --scenario "$tmp/damper_start.json"
printf '{"extends": "point", "avoidance": "sideways"}' > "$tmp/damper_mode.json"
expect_error 'avoidance: expected "escape" or "damper"' run --scenario "$tmp/damper_mode.json"
printf '{"extends": "point", "damper": {"xi": 100}}' > "$tmp/damper_fast.json"
expect_error "damper.xi: xi / (influence_m - safe_m) is 6.667 per period at 100 Hz, above 1" \
  run --scenario "$tmp/damper_fast.json" --avoidance damper --mode discrete --rate 100
expect_outcome 0 ok "outcome ok" run --scenario window --avoidance damper --mode discrete
if python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["avoidance"] == "damper" and d["damper"]["safe_m"] == 0.05 and d["clearance_infeasible_steps"] == 0 and d["clearance_unsolved_steps"] == 0 and d["clearance_rows_dropped_steps"] == 0 and d["clearance_active_steps"] > 0 and 0 < d["clearance_margin_m"] < d["clearance_margin_at_limits_m"] and d["min_distance_m"] >= 0.05 - d["clearance_margin_m"]' "$tmp/outcome.json"; then
  pass "damper JSON: avoidance, damper, clearance steps and margins, d_m >= d_s - margin"
else
  fail "damper JSON: $(head -c 900 "$tmp/outcome.json")"
fi
printf '{"task": "orientation"}' > "$tmp/bad_task.json"
expect_error 'task: expected "position" or "pose"' run --scenario "$tmp/bad_task.json"
expect_outcome 0 ok "outcome ok" run --scenario ur5e_position_elbow --bus loopback
if python3 -c 'import json,sys; d = json.load(open(sys.argv[1])); assert d["joints"] == 6 and d["bus"] == "loopback" and d["unsafe_commands"] == 0 and d["commands_sent"] > 0' "$tmp/outcome.json"; then
  pass "the 6-joint UR5e over the loopback bus: its commands, none unsafe"
else
  fail "UR5e loopback JSON: $(head -c 600 "$tmp/outcome.json")"
fi
expect_error "--silence: joint 7, but the arm has 6 joints" run --scenario ur5e_position_elbow --bus loopback --silence 7@1
# Every arm goes on SocketCAN: the UR5e gets as far as the interface (the vcan suite runs it).
expect_error "ntoa-sim: .*CAN" run --scenario ur5e_position_elbow --bus socketcan --can ntoa-none0

# Scenario rules: the noise block applies without --noise (and --noise overrides); defaults follow the robot.
out=$(run_sim run --scenario "$dir/constant_noise.json" 2>&1)
grep -q "noise=constant" <<<"$out" && pass "the scenario's noise block applies" || fail "noise block: $out"
out=$(run_sim run --scenario "$dir/constant_noise.json" --noise zero 2>&1)
grep -q "noise=zero" <<<"$out" && pass "--noise overrides the noise block" || fail "--noise override: $out"
out=$(run_sim run --scenario point --avoidance damper --mode discrete 2>&1)
grep -q "point ntoa avoidance=damper noise=zero" <<<"$out" && pass "the summary names the avoidance mode" || fail "avoidance in the summary: $out"
grep -q "avoidance damper: damper rows active in [1-9][0-9]* of 10001 steps" <<<"$out" &&
  ! grep -q "avoidance escape" <<<"$out" && pass "the summary says how often the damper acted" ||
  fail "damper activity in the summary: $out"
out=$(run_sim run --scenario point 2>&1)
grep -q "min d_m = 0.07[0-9]* m at link [1-9]" <<<"$out" && grep -q "avoidance escape: escape acted in [1-9][0-9]* of" <<<"$out" &&
  awk '/escape acted in/ { found = 1; if ($6 > $8) bad = 1 } END { exit !found || bad }' <<<"$out" &&
  pass "the summary names the nearest link and how often the escape acted" || fail "nearest link, escape activity: $out"
out=$(run_sim run --scenario "$dir/iiwa_alone.json" 2>&1); rc=$?
[ "$rc" -eq 0 ] && pass "{\"robot\": \"iiwa14\"} alone runs from the iiwa's own initial joints" || fail "iiwa alone: rc=$rc $out"

# Fault seeds: different seeds, different schedules.
counts=""
for seed in 1 2 3; do
  n=$(run_sim run --scenario "$dir/short_point.json" --bus loopback --drop 0.001 --fault-seed "$seed" --json - 2>/dev/null |
      python3 -c 'import json,sys; print(json.load(sys.stdin)["faults_injected"]["drop"])')
  counts="$counts $n"
done
if [ "$(tr ' ' '\n' <<<"$counts" | sed '/^$/d' | sort -u | wc -l)" -ge 2 ]; then pass "--fault-seed 1, 2, 3 inject$counts drops"; else fail "--fault-seed: drops$counts"; fi

# The full CAN path with faults: nothing unsafe, the faults in the JSON.
out=$(run_sim run --scenario point --bus loopback --drop 0.01 --corrupt 0.01 --silence 2@6 --lag 0.002 --json - 2>/dev/null); rc=$?
if [ "$rc" -eq 1 ] && grep -q '"unsafe_commands": 0' <<<"$out" && grep -q '"faults_injected"' <<<"$out" \
   && grep -q '"outcome": "safe_stop"' <<<"$out" && grep -q '"safe_stop_at_s": [0-9]' <<<"$out"; then
  pass "loopback run with faults: injected/detected faults, a safe stop (exit 1), 0 unsafe commands"
else
  fail "loopback run with faults: rc=$rc $out"
fi

# --plot writes the PNG and nothing beside it (where matplotlib is installed).
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  run_sim run --scenario "$dir/short_point.json" --plot "$tmp/fig.png" > /dev/null 2>&1; rc=$?
  if [ "$rc" -eq 0 ] && [ -s "$tmp/fig.png" ] && [ "$(ls "$tmp" | grep -c '^fig')" -eq 1 ]; then pass "--plot writes only the PNG"; else fail "--plot: rc=$rc $(ls "$tmp")"; fi
  # Paths reach the plotting script as they are (no shell between), and its scratch data goes to $TMPDIR.
  mkdir -p "$tmp/scratch"
  TMPDIR="$tmp/scratch" run_sim run --scenario "$dir/short_point.json" --plot "$tmp/it's \$(here).png" > /dev/null 2>&1; rc=$?
  if [ "$rc" -eq 0 ] && [ -s "$tmp/it's \$(here).png" ] && [ -z "$(ls "$tmp/scratch")" ]; then
    pass "--plot to a path with a quote and a dollar sign, scratch in TMPDIR and removed"
  else
    fail "--plot to \"it's \$(here).png\": rc=$rc $(ls "$tmp")"
  fi
  TMPDIR=/nonexistent expect_error "cannot write the plot's data into '/nonexistent' (TMPDIR)" run --scenario "$dir/short_point.json" --plot "$tmp/fig2.png"
fi

# A user scenario with another robot, path and obstacles runs like the built-in ones.
out=$(run_sim run --scenario "$dir/iiwa_two_obstacles.json" --noise random --json - 2>/dev/null); rc=$?
if [ "$rc" -ne 0 ] || ! grep -q '"scenario": "iiwa14-two-obstacles"' <<<"$out"; then
  fail "user scenario run: rc=$rc $out"
else
  pass "user scenario (iiwa14, two obstacles, random noise) runs"
fi
finish
