# SPDX-License-Identifier: Apache-2.0
# aarch64 Linux controllers with Debian's g++-aarch64-linux-gnu (the target: aarch64-linux-target.cmake).
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-linux-target.cmake)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
