#!/usr/bin/env bash
# The whole test suite from a clean build: installs what is missing, configures, builds, runs CTest for
# the host (unit, simulator, reproduction, vcan in a VM where needed) and for each Cortex-M target under
# QEMU (self-test, controller image, no-heap check), and the aarch64 Linux build whose host suite runs
# under qemu-aarch64 (vcan excluded: it needs the host's kernel or VM), the host suite under ASan + UBSan,
# the static analysis (lint label, in the host suite) and the fuzz targets (fuzz preset, clang). The targets' budget measurement is
# scripts/target_budget.sh (it reports the figures; docs/performance.md).
# Usage: scripts/test.sh            (as root on a fresh Debian 12; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
rm -rf build/host
cmake --preset host
cmake --build --preset host
ctest --preset host
# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer (no recovery). Not in it: the
# allocation test (it replaces malloc, which ASan owns), the separate UBSan test, the install test and vcan.
rm -rf build/host-sanitize
cmake --preset host-sanitize
cmake --build --preset host-sanitize
ctest --preset host-sanitize
rm -rf build/aarch64-linux
cmake --preset aarch64-linux
cmake --build --preset aarch64-linux
ctest --preset aarch64-linux
# libFuzzer targets (clang): frames and E2E, the app's receive path, the step and SVD, the scenario parser,
# each for a bounded number of executions from its seed corpus.
rm -rf build/fuzz
cmake --preset fuzz
cmake --build --preset fuzz
ctest --preset fuzz
for target in cortex-m3 cortex-m4f cortex-m7; do
  rm -rf "build/$target"
  cmake --preset "$target"
  cmake --build --preset "$target"
  ctest --preset "$target" -LE budget
done
