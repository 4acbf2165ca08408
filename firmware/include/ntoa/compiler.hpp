// ntoa/compiler.hpp - the compiler attributes the firmware relies on, in one place.
//
// NTOA_NOINLINE keeps a helper out of its caller. Used on the control loop's frame-handling helpers: when
// GCC inlines them into finish_cycle(), their CAN frame buffers become part of the frame that stays live
// underneath the NTOA step, the deepest call path (docs/performance.md, step stack budget).
#pragma once

//
// NTOA_ALWAYS_INLINE makes the compiler fold a constexpr body at calls with constant arguments (the
// fixed-point conversion of literals, which GCC would otherwise leave as a call in the step).
#if defined(__GNUC__) || defined(__clang__)
#define NTOA_NOINLINE __attribute__((noinline))
#define NTOA_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define NTOA_NOINLINE
#define NTOA_ALWAYS_INLINE inline
#endif
