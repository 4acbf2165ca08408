# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(ntoa VERSION 0.1.0 DESCRIPTION "Noise-tolerant obstacle avoidance firmware for redundant arms"
        LANGUAGES CXX)
# The licence of every file in the project (LICENSE); the installed package names it as ntoa_LICENSE.
set(NTOA_LICENSE "Apache-2.0")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(NTOA_BUILD_TESTS "Build the CppUTest suites" ${PROJECT_IS_TOP_LEVEL})
option(NTOA_BUILD_BENCH "Build the Google Benchmark suites" ${PROJECT_IS_TOP_LEVEL})
option(NTOA_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
# Debian ships kdl_parser and urdfdom for the build machine only (no arm64 package installs beside the
# amd64 one): the cross builds turn this off and lose the URDF reference tests, nothing else.
option(NTOA_URDF "The URDF reference tests (Debian's kdl_parser and urdfdom)" ON)
# The host-sanitize preset: the test programs that replace the allocator (unit.NoAllocation) or bring their
# own sanitizer (unit.FixedPointUbsan), and the install test, are neither built nor run there.
option(NTOA_SANITIZED "The whole build runs under AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Clang's AddressSanitizer replaces operator new, and so would CppUTest's leak detector: under the sanitizers
# LeakSanitizer finds the leaks (ASAN_OPTIONS detect_leaks=1) and CppUTest's detector is off.
if(NTOA_SANITIZED)
  add_compile_definitions(CPPUTEST_MEM_LEAK_DETECTION_DISABLED)
endif()

option(NTOA_WARNINGS_AS_ERRORS "Treat warnings in the project's own code as errors" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Bare-metal images: Eigen unrolls fixed-size expressions up to a cost of 110 by default, which on a
# Cortex-M3 (where every Q31.32 product is a call) costs flash without saving time; 20 keeps the short
# dot products unrolled and turns the 3x3 and 7x3 updates back into loops (measured: CHANGELOG.md, the
# Cortex-M entry; the current figures: docs/performance.md). Set for every
# translation unit of the build, so each Eigen template has one definition.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_compile_definitions(EIGEN_UNROLLING_LIMIT=20)
endif()

# Warnings for the project's own code. Eigen, KDL, CppUTest and benchmark come in as imported targets,
# whose include directories CMake marks as system headers, so their warnings never fail our build.
add_library(ntoa_warnings INTERFACE)
target_compile_options(ntoa_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast -Wnon-virtual-dtor
  -Wcast-align -Wnull-dereference -Wdouble-promotion -Wformat=2
  $<$<BOOL:${NTOA_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(firmware)
add_subdirectory(hal)

# Bare-metal Cortex-M (toolchains/arm-none-eabi.cmake): the firmware, the Cortex-M HAL and the on-target
# images with their QEMU tests; no simulator, host tests or benchmarks.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  enable_testing()
  add_subdirectory(tests/target)
  return()
endif()

# urdfdom, found once for ntoa-robot (host_sim) and the URDF reference tests (tests/support).
if(NTOA_URDF)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
endif()

add_subdirectory(apps)
add_subdirectory(host_sim)

if(NTOA_BUILD_TESTS OR NTOA_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()


if(NTOA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(NTOA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(NTOA_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
