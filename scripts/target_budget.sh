#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds each Cortex-M target, measures flash, static RAM, the control step's worst-case stack and the
# instructions per step under QEMU -icount (tests/target/budget.py through CTest's target.Budget), and
# writes the table into docs/performance.md between the "targets" markers. Reports every figure, met or not.
# Usage: scripts/target_budget.sh
set -uo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
for target in cortex-m3 cortex-m4f cortex-m7; do
  scripts/configure.sh "$target" > /dev/null && cmake --build --preset "$target" > /dev/null || exit 1
  ctest --preset "$target" -L budget > /dev/null  # a missed budget makes this fail; the JSON is written anyway
  [ -f "build/$target/budget-$target.json" ] || { echo "target_budget: no measurement for $target"; exit 1; }
done
/usr/bin/python3 tests/target/budget_table.py build/cortex-m3/budget-cortex-m3.json build/cortex-m4f/budget-cortex-m4f.json \
  build/cortex-m7/budget-cortex-m7.json docs/performance.md
