#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Configures one CMake preset (build/PRESET). A build directory that an earlier checkout generated with
# another generator (Unix Makefiles, before the presets named Ninja) is removed first: CMake refuses to
# switch generators in place.
# Usage: scripts/configure.sh PRESET [cmake arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/configure.sh PRESET [cmake arguments...]" >&2; exit 2; }
preset=$1
shift
cache="build/$preset/CMakeCache.txt"
if [ -f "$cache" ] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$cache"; then
  echo "configure: build/$preset was generated for $(sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' "$cache"); removing it" >&2
  rm -rf "build/$preset"
fi
cmake --preset "$preset" "$@"
