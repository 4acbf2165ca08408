#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs what is missing, builds, and reproduces the paper's section 4 into out/reproduce
# (reproduce.json, tables.md, figures/). Exits non-zero if any check against the paper fails.
# Usage: scripts/reproduce.sh        (as root on a fresh Debian 12; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/configure.sh host
cmake --build --preset host --target ntoa-sim
build/host/host_sim/ntoa-sim reproduce --out out/reproduce
