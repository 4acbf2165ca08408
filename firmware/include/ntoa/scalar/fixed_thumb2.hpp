// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/fixed_thumb2.hpp - the Q31.32 sum, difference and product of values in [-1, 1) as Thumb-2
// assembly for M-profile cores (Cortex-M3/M4/M7), selected by NTOA_FIXED_THUMB2; results as the portable
// definitions of fixed_arith.hpp and fixed_point.hpp, which every other build uses.
#pragma once

#include <cstdint>

#include "ntoa/compiler.hpp"
#include "ntoa/scalar/fixed_arith.hpp"

namespace ntoa {

// The Thumb-2 kernels need `asm goto` with outputs (GCC 11, Clang 11) and a little-endian core (a 64-bit
// value in r0:r1 low word first, which mul_q32 assumes); elsewhere, and with NTOA_PORTABLE_FIXED defined
// (CMake: -DNTOA_PORTABLE_FIXED=ON, or per target), the portable definitions are the whole implementation.
#if defined(__thumb2__) && defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && !defined(NTOA_PORTABLE_FIXED)
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && \
    (defined(__clang__) ? __clang_major__ >= 11 : __GNUC__ >= 11)
#define NTOA_FIXED_THUMB2 1
#endif
#endif
#ifndef NTOA_FIXED_THUMB2
#define NTOA_FIXED_THUMB2 0  // NOLINT(cppcoreguidelines-macro-usage): tested by #if, so a macro
#endif

#if NTOA_FIXED_THUMB2
namespace fixed_detail::thumb2 {
// r == -2^63, the high word tested first: one compare and branch in the common case (GCC's r == INT64_MIN
// compares both words).
NTOA_ALWAYS_INLINE bool is_int64_min(std::int64_t r) {
  return high_word_is_min(r) && static_cast<std::uint32_t>(r) == 0;
}
// GCC materialises __builtin_add_overflow's flag in a register on Thumb-2 (a compare and a move per sum);
// these branch on the V flag of the adds itself. Results as the portable definitions: a
// wrapped sum saturates toward the sign of a, and -2^63 (outside the symmetric range) to lowest().
// Return false on saturation; r is the raw result otherwise.
NTOA_ALWAYS_INLINE bool add(std::int64_t a, std::int64_t b, std::int64_t& r) {
  asm goto("adds %Q0, %Q1, %Q2\n\tadcs %R0, %R1, %R2\n\tbvs %l[saturate]"
           : "=&r"(r)
           : "r"(a), "r"(b)
           : "cc"
           : saturate);
  return !is_int64_min(r);
saturate:
  return false;
}
NTOA_ALWAYS_INLINE bool subtract(std::int64_t a, std::int64_t b, std::int64_t& r) {
  asm goto("subs %Q0, %Q1, %Q2\n\tsbcs %R0, %R1, %R2\n\tbvs %l[saturate]"
           : "=&r"(r)
           : "r"(a), "r"(b)
           : "cc"
           : saturate);
  return !is_int64_min(r);
saturate:
  return false;
}
// The Q31.32 product: operands within [-1, 1) as mul_q32_within_unit, straight-line on the registers
// of the call (a in r0:r1, b in r2:r3, the result in r0:r1, no stack frame); any other operands go on,
// registers untouched, to ntoa_q32_mul_general (the portable product; a tail call, so the stack of a
// product is that function's frame: tests/target/budget.py adds this edge, which GCC's call graph cannot
// see). Written whole in assembly because GCC's register allocation of the C++ version moves all four
// argument words through callee-saved registers and so needs a frame (8 more instructions per product).
[[gnu::naked, gnu::noinline]] inline std::int64_t mul_q32(std::int64_t, std::int64_t) {
  asm("cmp   r1, r1, asr #31\n\t"  // a within [-1, 1): its high word is 0 or all ones
      "it    eq\n\t"
      "cmpeq r3, r3, asr #31\n\t"
      "bne   1f\n\t"
      "and   ip, r1, r3\n\t"      // all ones when both are negative
      "and   r1, r1, r2\n\t"      // [a < 0] bl
      "and   r3, r3, r0\n\t"      // [b < 0] al
      "umull r0, r2, r0, r2\n\t"  // al bl
      "adds  r0, r0, #0x80000000\n\t"
      "adc   r0, r2, #0\n\t"  // floor((al bl + 2^31) / 2^32)
      "rsb   r2, ip, #0\n\t"  // + 2^32 when both are negative
      "subs  r0, r0, r1\n\t"
      "sbc   r2, r2, #0\n\t"
      "subs  r0, r0, r3\n\t"
      "sbc   r1, r2, #0\n\t"
      "bx    lr\n"
      "1:\n\t"
      "b.w   ntoa_q32_mul_general");  // +-16 MiB (a conditional branch would reach only +-1 MiB)
}
}  // namespace fixed_detail::thumb2
#endif

}  // namespace ntoa
