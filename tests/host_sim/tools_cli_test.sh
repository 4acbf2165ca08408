#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ntoa-soak's and ntoa-controller's command lines: --help works, bad input exits 2 with one line naming the
# option (before anything runs), the scalar vocabulary is double|float|fixed, limits are enforced.
# Usage: tools_cli_test.sh <ntoa-soak> <ntoa-controller>; NTOA_RUNNER runs cross-built binaries.
set -u
soak=$1
controller=$2
# shellcheck source=check_lib.sh
. "$(dirname "$0")/check_lib.sh"
expect_error() { expect_usage_error "$@"; }
for program in "$soak" "$controller"; do
  # shellcheck disable=SC2086
  out=$(${NTOA_RUNNER:-} "$program" --help 2>&1); rc=$?
  if [ "$rc" -eq 0 ] && grep -q "Usage:" <<<"$out" && grep -q -- "--scalar" <<<"$out"; then pass "$(basename "$program") --help"; else fail "$program --help: rc=$rc"; fi
done
expect_error "--scalar: 'q32' is not one of double|float|fixed" "$soak" --scalar q32
expect_error "--cycles: Value 0 not in range" "$soak" --cycles 0
expect_error "--seed: '-1' is not a non-negative integer" "$soak" --seed -1
expect_error "--cycles: At Most 1 required but received 2" "$soak" --cycles 5 --cycles 6
expect_error "--json: cannot write into '/nonexistent'" "$soak" --cycles 10 --json /nonexistent/soak.json
# The soak's scenes: one arm, the position task, at most four, a period the arm's table can carry at the
# soak's rate (1 kHz unless --rate).
scenes=$(dirname "$0")/scenarios
expect_error "--scenario $scenes/ur5e_elbow.json: its arm (ur5e, 6 joints) is not the first scene's (pa10, 7 joints); one soak runs one arm" "$soak" --scenario point "$scenes/ur5e_elbow.json"
expect_error "--scenario: at most 4 scenes" "$soak" --scenario point window point window point
expect_error "cannot open scenario file 'none.json'" "$soak" --scenario none.json
soak_scratch=$(mktemp -d)
printf '{"robot": "panda", "task": "pose"}' > "$soak_scratch/pose.json"
expect_error "--scenario $soak_scratch/pose.json: task: the soak runs the position task" "$soak" --scenario "$soak_scratch/pose.json"
python3 - "$soak_scratch/eight.json" <<'PY'
import json, sys
joint = {"a_m": 0.0, "alpha_rad": 1.5707963267948966, "d_m": 0.1, "min_rad": -2.9, "max_rad": 2.9, "max_velocity_radps": 2,
         "max_acceleration_radps2": 10}
json.dump({"robot": {"name": "eight", "convention": "standard", "joints": [joint] * 8}, "path": {"radius_m": 0.05}}, open(sys.argv[1], "w"))
PY
python3 - "$soak_scratch" <<'PY'
import json, sys
def block(d_m, max_rad):
    joint = {"a_m": 0.0, "alpha_rad": 1.5707963267948966, "d_m": d_m, "min_rad": -2.9, "max_rad": max_rad, "max_velocity_radps": 2,
             "max_acceleration_radps2": 10}
    return {"robot": {"name": "six", "convention": "standard", "joints": [joint] * 6}, "path": {"radius_m": 0.05}}
for name, d_m, max_rad in (("six_a", 0.1, 2.9), ("six_b", 0.2, 2.9), ("six_wide", 0.1, 7.5)):
    json.dump(block(d_m, max_rad), open(sys.argv[1] + "/" + name + ".json", "w"))
PY
expect_error "six_b.json: its arm (six, 6 joints) is not the first scene's (six, 6 joints); one soak runs one arm" "$soak" --scenario "$soak_scratch/six_a.json" "$soak_scratch/six_b.json"
expect_error "six_wide.json: joint 1's range \[-2.9, 7.5\] rad reaches the soak's out-of-range states (|q| >= 7 rad)" "$soak" --scenario "$soak_scratch/six_wide.json"
expect_error "eight.json: --rate: 1000 Hz is faster than the 8-joint arm.s message table allows within 60 % of the bus (a period of at least 1151 us: at most 869 Hz)" "$soak" --cycles 10 --scenario "$soak_scratch/eight.json"
expect_error "eight.json: --rate: 870 Hz is faster" "$soak" --cycles 10 --rate 870 --scenario "$soak_scratch/eight.json"
expect_error "--rate: 50 is not in \[100, 10000\]" "$soak" --rate 50
# shellcheck disable=SC2086
out=$(${NTOA_RUNNER:-} "$soak" --cycles 30000 --scenario "$scenes/ur5e_elbow.json" --json "$soak_scratch/ur5e.json" 2>&1); rc=$?
if [ "$rc" -eq 0 ] && grep -q '"robot": "ur5e", "joints": 6' "$soak_scratch/ur5e.json" && grep -q '"violations": 0' "$soak_scratch/ur5e.json"; then
  pass "a UR5e soak of 30,000 cycles: 6 drives, no violation"
else
  fail "UR5e soak: rc=$rc $(tail -n 3 <<<"$out")"
fi
expect_error "--rate: 1000 Hz is faster than the 8-joint arm's message table allows within 60 % of the bus (a period of at least 1151 us: at most 869 Hz)" "$controller" --can ntoa-none0 --scenario "$soak_scratch/eight.json"
rm -rf "$soak_scratch"
expect_error "--scenario is required" "$controller" --can vcan0
expect_error "--can is required" "$controller" --scenario point
expect_error "--linger: 1e300 is not in \[0, 3600\]" "$controller" --can vcan0 --scenario point --linger 1e300
expect_error "--rate: 0 is not in \[1, 10000\]" "$controller" --can vcan0 --scenario point --rate 0
expect_error "--scheme: 'pid' is not one of" "$controller" --can vcan0 --scenario point --scheme pid
expect_error "--lockstep-timeout needs --lockstep" "$controller" --can vcan0 --scenario point --lockstep-timeout 1
expect_error "--window-us must be shorter than the period" "$controller" --can vcan0 --scenario point --window-us 5000
expect_error "--budget-us: 0 is not in \[1, 1e+06\]" "$controller" --can vcan0 --scenario point --budget-us 0
# The controller reads a scenario file's cell fields (apps/cell) and refuses a bad one by name; the
# simulation's fields (noise, limits) are accepted and unused, so such a file gets as far as the CAN port.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
echo '{"extends": "point", "kp": -1}' > "$scratch/bad_gain.json"
echo '{"extends": "window", "obstacles": [{"type": "cylinder"}]}' > "$scratch/bad_obstacle.json"
echo '{"extends": "window", "obstacles": [{"type": "sphere", "position_m": [0, 0, 1]}]}' > "$scratch/no_radius.json"
echo '{"extends": "point", "noise": {"kind": "constant"}, "divergence_limit_m": 0.2, "safety_distance_m": 0.04}' > "$scratch/with_world.json"
expect_error "bad_gain.json': kp: must be >= 0" "$controller" --can vcan0 --scenario "$scratch/bad_gain.json"
expect_error "obstacles\[0\].type: unknown obstacle type 'cylinder'" "$controller" --can vcan0 --scenario "$scratch/bad_obstacle.json"
expect_error "obstacles\[0\].radius_m: missing" "$controller" --can vcan0 --scenario "$scratch/no_radius.json"
expect_error "cannot open scenario file '$scratch/none.json'" "$controller" --can vcan0 --scenario "$scratch/none.json"
# The controller takes any arm and either task (a UR5e and an iiwa's pose task get as far as the CAN port),
# but not the escape where a pose task leaves no null space (a 6-joint arm: refused naming the task, unless
# the scheme is MVN).
printf '{"robot": "ur5e"}' > "$scratch/ur5e.json"
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/ur5e.json"
printf '{"robot": "iiwa14", "task": "pose"}' > "$scratch/iiwa_pose.json"
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/iiwa_pose.json"
printf '{"robot": "ur5e", "task": "pose", "path": {"radius_m": 0.1}}' > "$scratch/ur5e_pose.json"
expect_error "task: a pose task on the ur5e (6 joints) leaves no null space for the escape; use kappa 0 (the scenario.s \"kappa\", or ntoa-sim.s --kappa) or the scheme mvn, or the position task" \
  "$controller" --can ntoa-none0 --scenario "$scratch/ur5e_pose.json"
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/ur5e_pose.json" --scheme mvn
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/with_world.json"
# --inputs bus: either task (the pose task's knots carry q_d), the obstacles a frame can describe.
expect_error "--inputs: bux not in {scenario,bus}" "$controller" --can vcan0 --scenario point --inputs bux
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/iiwa_pose.json" --inputs bus
expect_error "--inputs bus: obstacles\[0\]: a window cannot be reported over the bus (point, segment, sphere, capsule); \"perceived\": false makes it a fixture" "$controller" --can ntoa-none0 --scenario window --inputs bus
printf '%s' '{"extends": "window", "obstacles": [{"type": "window_z", "z_m": 1.15, "x_m": [-0.45, 0.14], "y_m": [-0.25, 0.17], "perceived": false}]}' > "$scratch/window_fixture.json"
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario "$scratch/window_fixture.json" --inputs bus
expect_error "ntoa-controller: .*CAN" "$controller" --can ntoa-none0 --scenario point --inputs bus
finish
