#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates the measured part of docs/reproduction.md, the README's summary table and docs/figures/ from
# `ntoa-sim reproduce` (scripts/reproduction_docs.py; the test docs.ReproductionCurrent checks them).
# Usage: scripts/update_reproduction_doc.sh   (after cmake --build --preset host)
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/reproduce
build/host/host_sim/ntoa-sim reproduce --out "$out"
mkdir -p docs/figures
cp "$out"/figures/*.png docs/figures/
python3 scripts/reproduction_docs.py --write "$out"
echo "updated docs/reproduction.md, README.md and docs/figures/"
