#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite from a clean build. Installs what is missing (scripts/setup.sh), then runs each
# suite in turn, every one of them even when an earlier one fails, and ends with a table of suites and the
# line "N passed, N failed". Exit status: 0 when every test of every chosen suite passed, 1 otherwise,
# 2 on bad usage.
#
# Suites (each a clean build of one CMake preset and its CTest run):
#   host        unit, simulator, reproduction, soak, lint, install and vcan (in a VM where the kernel has no CAN)
#   sanitize    the host suite under AddressSanitizer + UndefinedBehaviorSanitizer (no recovery), clang -O1, without
#               the programs that replace the allocator or bring their own sanitizer, and without sim.Reproduce
#               (unit.Reproduction runs the same simulations there: 15 s against 44 s on the host); sanitize and
#               aarch64 soak 200,000 cycles (NTOA_SOAK_CYCLES), not 1,000,000
#   aarch64     the host suite built for aarch64 Linux, run under qemu-aarch64, without sim.Reproduce (the paper's
#               simulations run once, in unit.Reproduction) and unit.FixedPointUbsan (a host build only)
#   fuzz        the libFuzzer targets (clang), a bounded number of executions each
#   cortex-m3, cortex-m4f, cortex-m7
#               the firmware on QEMU's mps2 boards: self-test, controller image, no heap, kernels
# The targets' budget measurement is scripts/target_budget.sh (it reports figures; docs/performance.md).
#
# Usage: scripts/test.sh [--only SUITE[,SUITE...]] [--list]     (as root on a fresh Debian 12; idempotent)
set -uo pipefail
cd "$(dirname "$0")/.."

all_suites=(host sanitize aarch64 fuzz cortex-m3 cortex-m4f cortex-m7)

preset_of() {
  case "$1" in
    host) echo host ;;
    sanitize) echo host-sanitize ;;
    aarch64) echo aarch64-linux ;;
    fuzz) echo fuzz ;;
    cortex-m*) echo "$1" ;;
  esac
}

# Extra CTest arguments: the budget label measures, it does not judge (scripts/target_budget.sh).
ctest_args_of() {
  case "$1" in
    cortex-m*) echo "-LE budget" ;;
  esac
}

usage() {
  echo "usage: scripts/test.sh [--only SUITE[,SUITE...]] [--list]   suites: ${all_suites[*]}"
}

chosen=("${all_suites[@]}")
while [ $# -gt 0 ]; do
  case "$1" in
    --only)
      [ $# -ge 2 ] && [ -n "$2" ] || { echo "test.sh: --only needs a comma-separated list of suites" >&2; exit 2; }
      [ -z "${only_given:-}" ] || { echo "test.sh: --only given twice" >&2; exit 2; }
      only_given=1
      IFS=, read -r -a chosen <<< "$2"
      for s in "${chosen[@]}"; do
        [ -n "$(preset_of "$s")" ] || { echo "test.sh: unknown suite '$s' (${all_suites[*]})" >&2; exit 2; }
      done
      shift 2 ;;
    --list) printf '%s\n' "${all_suites[@]}"; exit 0 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "test.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

scripts/setup.sh || { echo "test.sh: setup failed" >&2; exit 1; }

mkdir -p build
summary=build/test-summary.txt
: > "$summary"

# Runs one suite; appends "suite passed failed seconds note" to the summary.
run_suite() {
  local suite=$1 preset log start passed=0 failed=0 note=""
  preset=$(preset_of "$suite")
  log=build/test-$suite.log
  start=$(date +%s)
  echo "=== $suite (preset $preset; log $log)"
  rm -rf "build/$preset"
  if ! { cmake --preset "$preset" && cmake --build --preset "$preset"; } > "$log" 2>&1; then
    tail -n 30 "$log"
    failed=1
    note="build failed"
  else
    # shellcheck disable=SC2046
    ctest --preset "$preset" $(ctest_args_of "$suite") 2>&1 | tee -a "$log"
    passed=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2 \1/p' "$log" | tail -n 1 |
             awk '{ print $1 - $2 }')
    failed=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of.*/\1/p' "$log" | tail -n 1)
    if [ -z "$passed" ] || [ -z "$failed" ]; then
      passed=0; failed=1; note="no CTest summary"
    fi
  fi
  echo "$suite $passed $failed $(( $(date +%s) - start )) $note" >> "$summary"
}

for suite in "${chosen[@]}"; do run_suite "$suite"; done

echo
printf '%-12s %8s %8s %8s  %s\n' suite passed failed seconds note
total_passed=0
total_failed=0
while read -r suite passed failed seconds note; do
  printf '%-12s %8s %8s %8s  %s\n' "$suite" "$passed" "$failed" "$seconds" "$note"
  total_passed=$((total_passed + passed))
  total_failed=$((total_failed + failed))
done < "$summary"
echo "$total_passed passed, $total_failed failed"
[ "$total_failed" -eq 0 ]
