// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/fixed_arith.hpp - the exact integer arithmetic under the Q-format scalar (fixed_point.hpp):
// 32x32->64 and 64x64->128 products from 32-bit halves, the Q31.32 product's rounding, a scaled 64-bit
// division, magnitudes. No __int128, no undefined behaviour; constexpr throughout (the portable definitions
// every build can use, and the reference the Thumb-2 kernels are checked against).
#pragma once

#include <cstdint>

namespace ntoa {

namespace fixed_detail {

struct U128 {
  std::uint64_t hi;
  std::uint64_t lo;
};

// The four partial products are 32x32->64 (one UMULL each on ARMv7-M).
constexpr std::uint64_t mul_u32(std::uint32_t a, std::uint32_t b) { return static_cast<std::uint64_t>(a) * b; }

constexpr U128 mul_u64(std::uint64_t a, std::uint64_t b) {
  const auto a_lo = static_cast<std::uint32_t>(a), a_hi = static_cast<std::uint32_t>(a >> 32);
  const auto b_lo = static_cast<std::uint32_t>(b), b_hi = static_cast<std::uint32_t>(b >> 32);
  const std::uint64_t ll = mul_u32(a_lo, b_lo), lh = mul_u32(a_lo, b_hi), hl = mul_u32(a_hi, b_lo),
                      hh = mul_u32(a_hi, b_hi);
  const std::uint64_t mid = (ll >> 32) + (lh & 0xffffffffu) + (hl & 0xffffffffu);
  return {hh + (lh >> 32) + (hl >> 32) + (mid >> 32), (mid << 32) | (ll & 0xffffffffu)};
}

// round(ma mb / 2^32) for magnitudes ma, mb <= 2^63, ties toward +infinity of the signed result (a
// negative result's magnitude rounds down on a tie), from the four 32x32->64 partial products without
// a 128-bit intermediate (UMULLs and adds on ARMv7-M). With both high words <= 2^31 none of
// the sums below can leave 64 bits. A result of 2^64 or more is returned as 2^64 - 1 (to saturate).
constexpr std::uint64_t mul_q32_magnitudes(std::uint64_t ma, std::uint64_t mb, bool negative) {
  const auto al = static_cast<std::uint32_t>(ma), ah = static_cast<std::uint32_t>(ma >> 32);
  const auto bl = static_cast<std::uint32_t>(mb), bh = static_cast<std::uint32_t>(mb >> 32);
  const std::uint64_t half = (std::uint64_t{1} << 31) - (negative ? 1u : 0u);
  const std::uint64_t low = mul_u32(al, bl) + half;
  // No shortcuts for small operands here: operands in [-1, 1) take the short forms below (mul_raw_portable).
  const std::uint64_t mid = (low >> 32) + mul_u32(al, bh) + mul_u32(ah, bl);
  const std::uint64_t top = (mid >> 32) + mul_u32(ah, bh);
  return (top >> 32) != 0 ? ~std::uint64_t{0} : (top << 32) | (mid & 0xffffffffu);
}

// True for raw values in [-2^32, 2^32) (Q31.32 values in [-1, 1)): the high word is 0 or all ones, a sign
// extension of nothing. Sines, cosines, unit vectors and the scaled SVD columns mostly are.
constexpr bool within_unit_q32(std::int64_t v) {
  const auto high = static_cast<std::int32_t>(v >> 32);
  // An arithmetic shift (GCC and Clang define it so; C++20 requires it). GCC compiles this form to one
  // compare (cmp r1, r1, asr #31), the unsigned range test to three.
  // cppcheck-suppress shiftTooManyBitsSigned
  return high == (high >> 31);
}

// floor((al bl + 2^31) / 2^32) for the unsigned low words: the rounded low partial product of both short
// forms below (< 2^32).
constexpr std::uint64_t rounded_low_product(std::uint32_t al, std::uint32_t bl) {
  return (mul_u32(al, bl) + (std::uint64_t{1} << 31)) >> 32;
}

// round(a b / 2^32), ties toward +infinity, for a and b within_unit_q32: with a = al - 2^32 [a < 0] (al the
// low word, unsigned) and b likewise, a b = al bl - 2^32 ([a < 0] bl + [b < 0] al) + 2^64 [a < 0][b < 0],
// so floor((a b + 2^31) / 2^32) = floor((al bl + 2^31) / 2^32) - [a < 0] bl - [b < 0] al + 2^32 [both].
// One 32x32->64 multiply, no magnitudes, no saturation (|result| <= 2^32).
constexpr std::int64_t mul_q32_within_unit(std::int64_t a, std::int64_t b) {
  const auto al = static_cast<std::uint32_t>(a), bl = static_cast<std::uint32_t>(b);
  const auto a_negative = static_cast<std::uint32_t>(a >> 32),
             b_negative = static_cast<std::uint32_t>(b >> 32);  // masks
  const auto rounded = static_cast<std::int64_t>(rounded_low_product(al, bl));
  const std::int64_t both_negative = static_cast<std::int64_t>(a_negative & b_negative & 1u) << 32;
  return rounded - static_cast<std::int64_t>(a_negative & bl) - static_cast<std::int64_t>(b_negative & al) +
         both_negative;
}

// round(a b / 2^32) for a within_unit_q32 and b with a high word other than -2^31 (b >= -2^63 + 2^32): with
// b = bl + 2^32 bh (bh signed), the terms above gain al bh - 2^32 [a < 0] bh, all exact modulo 2^64; the
// result, |a b| / 2^32 <= |b|, is then exact in int64 and never saturates.
constexpr std::int64_t mul_q32_unit_by_any(std::int64_t a, std::int64_t b) {
  const auto al = static_cast<std::uint32_t>(a), bl = static_cast<std::uint32_t>(b);
  const auto a_negative = static_cast<std::uint32_t>(a >> 32);  // mask
  const auto bh = static_cast<std::int32_t>(b >> 32);
  const std::uint64_t rounded = rounded_low_product(al, bl);
  const auto cross = static_cast<std::uint64_t>(static_cast<std::int64_t>(al) * bh);  // |al bh| < 2^63
  const std::uint64_t high_term = static_cast<std::uint64_t>(a_negative & static_cast<std::uint32_t>(bh)) << 32;
  return static_cast<std::int64_t>(rounded + cross - (a_negative & bl) - high_term);
}

constexpr bool high_word_is_min(std::int64_t v) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(v) >> 32) == 0x80000000u;
}

constexpr U128 add(U128 x, std::uint64_t y) {
  const std::uint64_t lo = x.lo + y;
  return {x.hi + (lo < x.lo ? 1u : 0u), lo};
}

// x >> s for 0 < s < 64.
constexpr U128 shift_right(U128 x, int s) { return {x.hi >> s, (x.lo >> s) | (x.hi << (64 - s))}; }
// x << s for 0 < s < 64.
constexpr U128 shift_left(U128 x, int s) { return {(x.hi << s) | (x.lo >> (64 - s)), x.lo << s}; }

// Number of leading zero bits of a nonzero 64-bit value.
constexpr int leading_zeros(std::uint64_t v) { return __builtin_clzll(v); }

// floor(a 2^frac_bits / d) for d != 0, computed with 64-bit divisions only: the integer part first, then
// the fractional bits in chunks as wide as the divisor leaves room for (r < d, so r << clz(d) cannot
// overflow). At most frac_bits chunks (clz(d) >= 1 for d < 2^63), typically one or two. Returns false
// when the quotient needs more than 63 - frac_bits integer bits (the caller saturates).
constexpr bool div_scaled(std::uint64_t a, std::uint64_t d, int frac_bits, std::uint64_t& quotient,
                          std::uint64_t& remainder) {
  std::uint64_t q = a / d, r = a % d;
  if ((q >> (63 - frac_bits)) != 0) return false;
  const int room = leading_zeros(d);
  for (int remaining = frac_bits; remaining > 0;) {
    const int s = remaining < room ? remaining : room;
    r <<= s;
    q = (q << s) | (r / d);
    r %= d;
    remaining -= s;
  }
  quotient = q;
  remainder = r;
  return true;
}

constexpr std::uint64_t magnitude(std::int64_t v) {
  return v < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
}

}  // namespace fixed_detail

}  // namespace ntoa
