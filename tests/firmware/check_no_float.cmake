# SPDX-License-Identifier: Apache-2.0
# Fails if the object file OBJECT contains floating-point arithmetic or conversions: x87 / SSE on x86-64,
# the scalar FP instructions on aarch64. OBJDUMP is the toolchain's objdump.
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${OBJECT} OUTPUT_VARIABLE asm RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${OBJECT}")
endif()
string(REGEX MATCHALL "[ \t](fld|fild|fstp|fmul|fadd|fdiv|cvt[a-z0-9]+|mulsd|addsd|subsd|divsd|sqrtsd|ucomisd|comisd|mulss|addss|subss|divss|sqrtss|fsub|fsqrt|fmadd|fmsub|fnmul|fcmp|fcvt[a-z0-9]*|scvtf|ucvtf)[ \t]" hits "${asm}")
list(LENGTH hits count)
if(count GREATER 0)
  list(REMOVE_DUPLICATES hits)
  message(FATAL_ERROR "floating-point instructions in the fixed-point step: ${hits}")
endif()
message(STATUS "fixed-point step: integer instructions only")
