#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ntoa-candecode as a user meets it: frames it crafts decode cleanly, a frame of the wrong length (a 30-byte
# JOINT_COMMAND, as the SocketCAN port once sent) is reported and fails the log, a file that is not a
# candump -L log is bad input, and bad arguments are one-line errors.
# Usage: candecode_test.sh <ntoa-candecode>; NTOA_RUNNER runs a cross-built binary.
set -u
dec=$1
# shellcheck source=check_lib.sh
. "$(dirname "$0")/check_lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2086
run_dec() { ${NTOA_RUNNER:-} "$dec" "$@"; }
expect_error() { local pattern=$1; shift; expect_usage_error "$pattern" "$dec" "$@"; }
expect_error "POSITION_RAD: 'abc' is not a finite number" state 3 abc 7
expect_error "JOINT: Value 9 not in range" state 9 0.1 7
expect_error "COUNTER: Value 16 not in range" state 3 0.1 16
expect_error "not expected" state 3 0.1 7 extra
expect_error "unknown command 'decode'" decode x
printf '\x7fELF\x02\x01\x01\x00binary\n' > "$tmp/binary.bin"
expect_error "line 1 is not a candump -L frame" log "$tmp/binary.bin"
frame=$(run_dec state 2 0.5 3)
echo "(1700000000.000100) vcan0 $frame" > "$tmp/good.log"
expect_error "not expected: .* --jsn" log "$tmp/good.log" --jsn "$tmp/out.json"

out=$(run_dec log "$tmp/good.log"); rc=$?
if [ "$rc" -eq 0 ] && python3 -c 'import json,sys; d = json.loads(sys.argv[1]); assert d["frames"] == 1 and d["wrong_lengths"] == 0 and d["e2e_errors"] == 0' "$out"; then
  pass "a crafted JOINT_STATE decodes cleanly"
else
  fail "good log: rc=$rc $out"
fi
# A JOINT_COMMAND of 30 bytes: not a legal CAN FD length, and not the DBC's 32.
printf '(1700000000.000200) vcan0 20A##1%060d\n' 0 >> "$tmp/bad.log"
out=$(run_dec log "$tmp/bad.log"); rc=$?
if [ "$rc" -eq 1 ] && grep -q '"wrong_length":{"JOINT_COMMAND":1}' <<<"$out"; then pass "a 30-byte JOINT_COMMAND is a wrong length (exit 1)"; else fail "30-byte command: rc=$rc $out"; fi
finish
