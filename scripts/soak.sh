#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the fault-injection soak (1,000,000 cycles unless given) for the controller in double, float and
# Q31.32 and writes the summaries into docs/reliability.md between the "soak" markers. Exits non-zero if an
# invariant failed in any of them.
# Usage: scripts/soak.sh [cycles] [seed]
set -uo pipefail
cd "$(dirname "$0")/.."
cycles=${1:-1000000}
seed=${2:-1}
[ -x build/host/host_sim/ntoa-soak ] || { scripts/configure.sh host > /dev/null && cmake --build --preset host --target ntoa-soak > /dev/null; } || exit 1
summary=$(mktemp)
part=$(mktemp)
status=0
for scalar in double float fixed; do
  build/host/host_sim/ntoa-soak --cycles "$cycles" --seed "$seed" --scalar "$scalar" --markdown "$part" || status=1
  { cat "$part"; echo; } >> "$summary"
done
rm -f "$part"
/usr/bin/python3 - "$summary" docs/reliability.md <<'PY'
import sys
summary, doc = open(sys.argv[1]).read().strip(), sys.argv[2]
text = open(doc).read()
begin, end = "<!-- soak:begin -->", "<!-- soak:end -->"
a, b = text.index(begin) + len(begin), text.index(end)
open(doc, "w").write(text[:a] + "\n" + summary + "\n" + text[b:])
PY
rm -f "$summary"
exit $status
