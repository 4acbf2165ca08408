#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ntoa-dbc's command line: --help works, stdout is a DBC that canmatrix (a standard reader, not ntoa's)
# loads with every frame of the J-joint table at its length and format, and bad options exit 2 with one
# line naming the option. Usage: dbc_cli_test.sh <ntoa-dbc>; NTOA_RUNNER runs a cross-built one.
# shellcheck disable=SC2086  # NTOA_RUNNER is a command line
set -u
dbc=$1
# shellcheck source=check_lib.sh
. "$(dirname "$0")/check_lib.sh"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

out=$(${NTOA_RUNNER:-} "$dbc" --help 2>&1); rc=$?
if [ "$rc" -eq 0 ] && grep -q "Usage:" <<<"$out" && grep -q -- "--joints" <<<"$out"; then pass "--help"; else fail "--help: rc=$rc"; fi

# canmatrix is Debian's python3-canmatrix (scripts/setup.sh): the system python3 may not be the first on PATH.
py=python3
for candidate in python3 /usr/bin/python3; do "$candidate" -c 'import canmatrix.formats' 2>/dev/null && py=$candidate && break; done
for joints in 6 8; do
  if ${NTOA_RUNNER:-} "$dbc" --joints "$joints" > "$scratch/arm.dbc" 2> "$scratch/err" && [ ! -s "$scratch/err" ] &&
     "$py" - "$scratch/arm.dbc" "$joints" <<'PY'
import logging, sys
logging.basicConfig(level=logging.ERROR)
import canmatrix.formats
joints = int(sys.argv[2])
db = canmatrix.formats.loadp_flat(sys.argv[1])
frames = {f.arbitration_id.id: f for f in db.frames}
assert len(frames) == 1 + joints + 1 + 1 + 2 * (joints + 1) + 1 + 2, sorted(frames)
states = [frames[0x180 + j] for j in range(1, joints + 1)]
assert all(f.size == 8 and f.is_fd for f in states), [(f.name, f.size) for f in states]
command = frames[0x20A]
assert command.is_fd and command.size == (32 if 4 + 4 * joints <= 32 else 48), command.size
assert len([s for s in command.signals if s.name.startswith("CMD_Velocity")]) == joints
assert frames[0x30A].is_fd and frames[0x30A].size == 64 and len(frames[0x30A].signals) == 18, frames[0x30A].size
assert frames[0x40A].is_fd and frames[0x40A].size == 48 and len(frames[0x40A].signals) == 16, frames[0x40A].size
assert not frames[0x701].is_fd and frames[0x700 + joints].size == 1 and (0x700 + joints + 1) not in frames
PY
  then
    pass "--joints $joints: canmatrix reads every frame of the table"
  else
    fail "--joints $joints: $(cat "$scratch/err")"
  fi
done
if ${NTOA_RUNNER:-} "$dbc" --out "$scratch/seven.dbc" && [ "$(${NTOA_RUNNER:-} "$dbc")" = "$(cat "$scratch/seven.dbc")" ]; then pass "--out writes what stdout gets"; else fail "--out"; fi
expect_usage_error "--joints: Value 10 not in range" "$dbc" --joints 10
expect_usage_error "--joints" "$dbc" --joints seven
expect_usage_error "--out: cannot write into '/nonexistent'" "$dbc" --out /nonexistent/a.dbc
expect_usage_error "The following arguments were not expected" "$dbc" --joint 7
finish
