# SPDX-License-Identifier: Apache-2.0
# The Thumb-2 kernel guard: the default build takes the kernels; NTOA_PORTABLE_FIXED, a big-endian core and
# a compiler without asm goto outputs (GCC before 11, simulated by redefining __GNUC__) take the portable code.
# Arguments: -DCXX=<arm compiler> -DCPU=<-mcpu value> -DINCLUDE_DIR=<firmware/include> -DSOURCE=<kernel_guard.cpp>.
set(cases "1|-DNTOA_GUARD_DEFAULT_FLAGS" "0|-DNTOA_PORTABLE_FIXED" "0|-mbig-endian" "0|-U__GNUC__,-D__GNUC__=10")
foreach(entry IN LISTS cases)
  string(REGEX REPLACE "[|,]" ";" parts "${entry}")  # expected|flag,flag...
  list(GET parts 0 expect)
  list(SUBLIST parts 1 -1 flags)
  execute_process(COMMAND ${CXX} -std=c++17 -mcpu=${CPU} -mthumb ${flags} -DEXPECT_THUMB2=${expect} -I${INCLUDE_DIR}
                          -fsyntax-only ${SOURCE} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kernel guard: with '${flags}' the build did not select ${expect}:\n${err}")
  endif()
  message(STATUS "kernel guard: '${flags}' selects ${expect}")
endforeach()
