# SPDX-License-Identifier: Apache-2.0
# check_lib.sh - what the command-line test scripts share (sourced, not run): ok / FAIL lines with a
# failure count, the check that a program refuses bad input (exit 2, one line naming the problem), and
# the closing verdict. NTOA_RUNNER (e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu") runs cross-built programs.
failures=0
pass() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_usage_error PATTERN PROGRAM ARGS...
expect_usage_error() {
  local pattern=$1; shift
  local out rc
  # shellcheck disable=SC2086  # NTOA_RUNNER is a command line
  out=$(${NTOA_RUNNER:-} "$@" 2>&1); rc=$?
  if [ "$rc" -eq 2 ] && grep -q -- "$pattern" <<<"$out" && [ "$(wc -l <<<"$out")" -eq 1 ]; then
    pass "$pattern"
  else
    fail "$(basename "$1") ${*:2} -> rc=$rc, output: $out (wanted exit 2 and one line matching '$pattern')"
  fi
}

finish() {
  [ "$failures" -eq 0 ] && echo "PASS" || echo "$failures failure(s)"
  exit "$failures"
}
