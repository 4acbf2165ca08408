# SPDX-License-Identifier: Apache-2.0
# Compiles fixed_misuse.cpp once per CASE: the control (0) must compile, every misuse (1..5) must fail, and
# fail on the conversion (deleted for floating point, absent for bool), not on some unrelated error.
# Arguments: -DCXX=<compiler> -DINCLUDE_DIR=<firmware/include> -DSOURCE=<fixed_misuse.cpp>.
foreach(case 0 1 2 3 4 5)
  execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -I${INCLUDE_DIR} -DCASE=${case} ${SOURCE}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(case EQUAL 0)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "compile_fail: the control case does not compile:\n${err}")
    endif()
  elseif(rc EQUAL 0)
    message(FATAL_ERROR "compile_fail: misuse ${case} compiled")
  elseif(NOT err MATCHES "deleted|no matching function|conversion from")
    message(FATAL_ERROR "compile_fail: misuse ${case} failed for another reason:\n${err}")
  else()
    message(STATUS "misuse ${case} refused by the compiler")
  endif()
endforeach()
