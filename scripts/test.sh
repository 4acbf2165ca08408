#!/usr/bin/env bash
# The whole test suite from a clean build: installs what is missing, configures, builds, runs CTest.
# Usage: scripts/test.sh            (as root on a fresh Debian 12; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
rm -rf build/host
cmake --preset host
cmake --build --preset host
ctest --preset host
