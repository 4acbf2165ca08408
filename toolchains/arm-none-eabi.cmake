# SPDX-License-Identifier: Apache-2.0
# Bare-metal Cortex-M with Debian's arm-none-eabi-gcc (newlib, libstdc++). Choose the core with
# -DNTOA_CPU=cortex-m3 | cortex-m4f | cortex-m7 (the presets do): M3 has no FPU (fixed point), M4F a
# single-precision FPU (float), M7 a double-precision FPU (double).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code yet when CMake probes the compiler

set(NTOA_CPU "cortex-m4f" CACHE STRING "cortex-m3, cortex-m4f or cortex-m7")
if(NTOA_CPU STREQUAL "cortex-m3")
  set(_cpu "-mcpu=cortex-m3 -mfloat-abi=soft")
elseif(NTOA_CPU STREQUAL "cortex-m4f")
  set(_cpu "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
elseif(NTOA_CPU STREQUAL "cortex-m7")
  set(_cpu "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
else()
  message(FATAL_ERROR "NTOA_CPU must be cortex-m3, cortex-m4f or cortex-m7, not '${NTOA_CPU}'")
endif()
set(CMAKE_C_FLAGS_INIT "${_cpu} -mthumb -ffunction-sections -fdata-sections")
# -fno-math-errno: the firmware never reads errno, and without it sqrt stays a call (to set EDOM) instead
# of one VSQRT instruction on the FPU cores.
set(CMAKE_CXX_FLAGS_INIT "${_cpu} -mthumb -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fno-math-errno")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_cpu} -mthumb -nostartfiles -Wl,--gc-sections --specs=nano.specs --specs=nosys.specs")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
