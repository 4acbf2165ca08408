# SPDX-License-Identifier: Apache-2.0
# The aarch64 Linux target both aarch64 toolchain files share (included by aarch64-linux-clang.cmake and
# aarch64-linux-gnu.cmake, which choose the compiler): the test suite runs under qemu-aarch64 (user mode) through
# CMAKE_CROSSCOMPILING_EMULATOR; target libraries (CppUTest, KDL) come from Debian's arm64 packages (multiarch;
# scripts/setup.sh --aarch64 installs them).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
