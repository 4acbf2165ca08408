#!/usr/bin/env bash
# ntoa-sim's command line on bad input: each case must exit non-zero with a one-line error naming the problem.
# Usage: cli_test.sh <ntoa-sim> <scenario folder>; NTOA_RUNNER (e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu")
# runs a cross-built ntoa-sim.
set -u
sim=$1
dir=$2
failures=0
expect_error() {
  local pattern=$1; shift
  local out rc
  # shellcheck disable=SC2086  # NTOA_RUNNER is a command line
  out=$(${NTOA_RUNNER:-} "$sim" "$@" 2>&1); rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q -- "$pattern" <<<"$out" || [ "$(wc -l <<<"$out")" -ne 1 ]; then
    echo "FAIL: ntoa-sim $* -> rc=$rc, output: $out (wanted one line matching '$pattern')"
    failures=$((failures + 1))
  else
    echo "ok: $pattern"
  fi
}
expect_error "missing command" 
expect_error "unknown command 'fly'" fly
expect_error "unknown option '--speed'" run --scenario point --speed 3
expect_error "run needs --scenario" run
expect_error "unknown scheme 'pid'" run --scenario point --scheme pid
expect_error "unknown noise 'pink'" run --scenario point --noise pink
expect_error "unknown mode 'hybrid'" run --scenario point --mode hybrid
expect_error "--kp must be >= 0" run --scenario point --kp -5
expect_error "--kp expects a number" run --scenario point --kp ten
expect_error "--rate must be > 0" run --scenario point --mode discrete --rate 0
expect_error "--rate applies to --mode discrete only" run --scenario point --rate 500
expect_error "--seed expects a non-negative integer" run --scenario point --noise random --seed -3
expect_error "unknown scalar 'half'" run --scenario point --mode discrete --scalar half
expect_error "--scalar float|fixed needs --mode discrete" run --scenario point --scalar fixed
expect_error "option --json needs a value" run --scenario point --json
expect_error "cannot open scenario file" run --scenario "$dir/does_not_exist.json"
expect_error "is not valid JSON" run --scenario "$dir/malformed.json"
expect_error "escape: d1_m must be greater than d2_m" run --scenario "$dir/bad_thresholds.json"
expect_error "outside the workspace" run --scenario "$dir/outside_workspace.json"
expect_error "obstacles\[0\].position_m: expected an array of 3 numbers" run --scenario "$dir/bad_vector.json"
expect_error "unknown field 'speed'" run --scenario "$dir/unknown_field.json"
expect_error "unknown bus 'usb'" run --scenario point --bus usb
expect_error "--bus loopback needs --mode discrete" run --scenario point --bus loopback --mode continuous
expect_error "--drop needs --bus loopback" run --scenario point --mode discrete --drop 0.1
expect_error "--corrupt expects a probability in \[0, 1\]" run --scenario point --bus loopback --corrupt 1.5
expect_error "add up to more than 1" run --scenario point --bus loopback --drop 0.6 --duplicate 0.6
expect_error "--silence expects JOINT@T" run --scenario point --bus loopback --silence 9@1
expect_error "--silence expects JOINT@T" run --scenario point --bus loopback --silence 3
expect_error "--lag expects a time constant" run --scenario point --bus loopback --lag -1
expect_error "--fault-seed expects a non-negative integer" run --scenario point --bus loopback --fault-seed x
# The full CAN path with faults: a safe stop, nothing unsafe, the summary in the JSON.
out=$(${NTOA_RUNNER:-} "$sim" run --scenario point --bus loopback --drop 0.01 --corrupt 0.01 --silence 2@6 --lag 0.002 --json - 2>&1); rc=$?
if [ "$rc" -ne 0 ] || ! grep -q '"unsafe_commands": 0' <<<"$out" || ! grep -q '"faults_injected"' <<<"$out" \
   || ! grep -q '"faults_detected"' <<<"$out" || ! grep -q '"safe_stop_at_s": [0-9]' <<<"$out"; then
  echo "FAIL: loopback run with faults: rc=$rc $out"; failures=$((failures + 1))
else
  echo "ok: loopback run with faults reports injected/detected faults, a safe stop and 0 unsafe commands"
fi
# A user scenario with another robot, path and obstacles runs like the built-in ones.
out=$(${NTOA_RUNNER:-} "$sim" run --scenario "$dir/iiwa_two_obstacles.json" --noise random --json - 2>&1); rc=$?
if [ "$rc" -ne 0 ] || ! grep -q '"scenario": "iiwa14-two-obstacles"' <<<"$out"; then
  echo "FAIL: user scenario run: rc=$rc $out"; failures=$((failures + 1))
else
  echo "ok: user scenario (iiwa14, two obstacles, random noise) runs"
fi
[ "$failures" -eq 0 ] && echo "PASS" || echo "$failures failure(s)"
exit "$failures"
