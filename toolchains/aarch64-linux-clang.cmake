# SPDX-License-Identifier: Apache-2.0
# aarch64 Linux controllers with clang (--target aarch64-linux-gnu) on Debian's aarch64 GNU toolchain: its
# binutils, libstdc++ and C library (g++-aarch64-linux-gnu); the test suite runs under qemu-aarch64 (user mode)
# through CMAKE_CROSSCOMPILING_EMULATOR. Target libraries (CppUTest, KDL) come from Debian's arm64 packages
# (multiarch; scripts/setup.sh --aarch64 installs them). aarch64-linux-gnu.cmake is the same target with GCC.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER clang++)
set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
# Clang contracts a*b+c into one fused multiply-add by default; GCC in ISO C++ mode does not. Off, so that a
# result moves with the target's arithmetic, not with the compiler's choice of contraction.
set(CMAKE_CXX_FLAGS_INIT -ffp-contract=off)
# The build machine's binutils read no aarch64 objects: archives and the disassembly checks use the cross ones.
set(CMAKE_AR /usr/bin/aarch64-linux-gnu-ar CACHE FILEPATH "")
set(CMAKE_RANLIB /usr/bin/aarch64-linux-gnu-ranlib CACHE FILEPATH "")
set(CMAKE_OBJDUMP /usr/bin/aarch64-linux-gnu-objdump CACHE FILEPATH "")
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
