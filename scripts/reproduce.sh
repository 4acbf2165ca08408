#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the controller on the paper's scenes.
# Usage: scripts/reproduce.sh        (as root on a fresh Debian 12; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset host
cmake --build --preset host --target ntoa-demo
build/host/host_sim/ntoa-demo
