#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Static analysis of firmware/ and hal/: clang-tidy (.clang-tidy at the top) and cppcheck, zero findings
# or a suppression with its reason beside it. Exit 0 when clean, 1 with the findings printed.
# Usage: tests/lint/run_lint.sh clang-tidy|cppcheck
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
includes=(-I"$root/firmware/include" -I"$root/hal/include" -I"$root/hal/loopback/include" -I"$root/hal/linux/include"
          -I"$root/hal/cortex_m/include")
host_flags=(-std=c++17 -fno-exceptions "${includes[@]}" -isystem /usr/include/eigen3)

# arm-none-eabi-g++'s own C++ include directories, so the Cortex-M sources are read as the target sees them.
arm_system_includes() {
  arm-none-eabi-g++ -mcpu=cortex-m4 -mthumb -xc++ -E -v /dev/null 2>&1 |
    sed -n '/#include <...> search starts here:/,/End of search list./p' | grep '^ ' | sed 's/^ */-isystem/'
}

case "${1:-}" in
  clang-tidy)
    status=0
    clang-tidy --quiet --config-file="$root/.clang-tidy" tests/lint/lint_all.cpp hal/linux/src/*.cpp -- "${host_flags[@]}" || status=1
    mapfile -t arm_inc < <(arm_system_includes)
    clang-tidy --quiet --config-file="$root/.clang-tidy" hal/cortex_m/src/*.cpp -- --target=arm-none-eabi -mcpu=cortex-m4 \
      -mfloat-abi=hard -mthumb -std=c++17 -fno-exceptions -nostdinc++ "${arm_inc[@]}" "${includes[@]}" || status=1
    [ $status -eq 0 ] && echo "lint: clang-tidy clean on firmware/ and hal/"
    exit $status
    ;;
  cppcheck)
    # --inline-suppr: each suppression sits beside its line with the reason. Global ones: useStlAlgorithm
    # (the firmware writes bounded raw loops on purpose: every bound visible, no iterator machinery).
    cppcheck --quiet --error-exitcode=1 --inline-suppr --std=c++17 --language=c++ --enable=warning,style,performance,portability \
      --suppress=missingIncludeSystem --suppress=unmatchedSuppression --suppress=useStlAlgorithm "${includes[@]}" \
      tests/lint/lint_all.cpp hal/linux/src hal/cortex_m/src && echo "lint: cppcheck clean on firmware/ and hal/"
    ;;
  *)
    echo "usage: $0 clang-tidy|cppcheck" >&2
    exit 2
    ;;
esac
