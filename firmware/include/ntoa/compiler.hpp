// SPDX-License-Identifier: Apache-2.0
// ntoa/compiler.hpp - the compiler attributes the firmware relies on, in one place.
//
// NTOA_NOINLINE keeps a helper out of its caller. Used on the control loop's frame-handling helpers and the
// controller's step phases: inlined, their locals become part of a frame that stays live underneath the
// deepest call path (docs/performance.md, step stack budget); and on the Q31.32 product, quotient, root
// and run-time conversion, which then exist once in flash with their operands in registers.
//
// NTOA_ALWAYS_INLINE makes the compiler fold a constexpr body at calls with constant arguments (the
// fixed-point conversion of literals, which GCC would otherwise leave as a call in the step).
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define NTOA_NOINLINE __attribute__((noinline))
#define NTOA_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define NTOA_NOINLINE
#define NTOA_ALWAYS_INLINE inline
#endif
