#!/usr/bin/env bash
# Regenerates the measured part of docs/reproduction.md and docs/figures/ from `ntoa-sim reproduce`.
# Usage: scripts/update_reproduction_doc.sh   (after cmake --build --preset host)
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/reproduce
build/host/host_sim/ntoa-sim reproduce --out "$out"
mkdir -p docs/figures
cp "$out"/figures/*.png docs/figures/
python3 - "$out/tables.md" docs/reproduction.md <<'PY'
import sys
begin, end = "<!-- BEGIN GENERATED: ntoa-sim reproduce -->", "<!-- END GENERATED -->"
tables = open(sys.argv[1]).read()
doc = open(sys.argv[2]).read()
head, rest = doc.split(begin, 1)
_, tail = rest.split(end, 1)
open(sys.argv[2], "w").write(head + begin + "\n\n" + tables + "\n" + end + tail)
PY
echo "updated docs/reproduction.md and docs/figures/"
