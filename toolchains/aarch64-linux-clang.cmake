# SPDX-License-Identifier: Apache-2.0
# aarch64 Linux controllers with clang (--target aarch64-linux-gnu) on Debian's aarch64 GNU toolchain: its
# binutils, libstdc++ and C library (g++-aarch64-linux-gnu); the target: aarch64-linux-target.cmake.
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-linux-target.cmake)
set(CMAKE_CXX_COMPILER clang++)
set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
# Clang contracts a*b+c into one fused multiply-add by default; GCC in ISO C++ mode does not. Off, so that a
# result moves with the target's arithmetic, not with the compiler's choice of contraction.
set(CMAKE_CXX_FLAGS_INIT -ffp-contract=off)
# The build machine's binutils read no aarch64 objects: archives and the disassembly checks use the cross ones.
set(CMAKE_AR /usr/bin/aarch64-linux-gnu-ar CACHE FILEPATH "")
set(CMAKE_RANLIB /usr/bin/aarch64-linux-gnu-ranlib CACHE FILEPATH "")
set(CMAKE_OBJDUMP /usr/bin/aarch64-linux-gnu-objdump CACHE FILEPATH "")
