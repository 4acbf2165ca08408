// ntoa/scalar/fixed_math.hpp - the math the algorithms need, for the Q-format scalar, integer-only:
// sqrt (exact integer square root, rounded), sin and cos (Cody-Waite reduction by pi/2 with a 62-bit
// constant, then Taylor polynomials on [-pi/4, pi/4]), abs; and the ScalarTraits specialisation that
// routes every algorithm's math here. Maximum errors are measured by tests/firmware/fixed_point_test.cpp
// and listed in docs/math.md.
#pragma once

#include "ntoa/scalar/fixed_point.hpp"
#include "ntoa/scalar/scalar_traits.hpp"

namespace ntoa {

namespace fixed_detail {

// floor(sqrt(n)) of a 128-bit n < 2^126, bit by bit from its highest nonzero bit pair (at most 63
// iterations, bounded). The root stays below 2^63 and the remainder below 2 root + 1, so both fit in 64 bits.
constexpr std::uint64_t isqrt_u128(U128 n, std::uint64_t& remainder) {
  const int bits = n.hi != 0 ? 128 - leading_zeros(n.hi) : (n.lo != 0 ? 64 - leading_zeros(n.lo) : 0);
  std::uint64_t rem = 0, root = 0;
  for (int pair = (bits + 1) / 2 - 1; pair >= 0; --pair) {
    const std::uint64_t two = pair >= 32 ? (n.hi >> (2 * (pair - 32))) & 3u : (n.lo >> (2 * pair)) & 3u;
    rem = (rem << 2) | two;
    const std::uint64_t trial = (root << 2) | 1u;
    root <<= 1;
    if (rem >= trial) {
      rem -= trial;
      root |= 1u;
    }
  }
  remainder = rem;
  return root;
}

}  // namespace fixed_detail

template <int F>
constexpr Fixed<F> abs(Fixed<F> x) {
  return x.raw() < 0 ? -x : x;
}

// sqrt(x) rounded to nearest; sqrt of a negative value returns 0 and sets the saturation flag.
template <int F>
Fixed<F> sqrt(Fixed<F> x) {
  if (x.raw() < 0) return Fixed<F>::report_saturation(Fixed<F>(0));
  // raw(result) = sqrt(raw(x) * 2^F)
  const fixed_detail::U128 n = fixed_detail::shift_left(fixed_detail::U128{0, static_cast<std::uint64_t>(x.raw())}, F);
  std::uint64_t rem = 0;
  std::uint64_t root = fixed_detail::isqrt_u128(n, rem);
  // Round: n - root^2 = rem; round up when rem > root (i.e. n >= (root + 1/2)^2).
  if (rem > root) ++root;
  return Fixed<F>::from_raw(static_cast<std::int64_t>(root));
}

namespace fixed_detail {

// pi/2 and 2/pi with 62 fractional bits.
constexpr std::uint64_t kHalfPiQ62 = 0x6487ED5110B4611AULL;
constexpr std::uint64_t kTwoOverPiQ62 = 0x28BE60DB9391054AULL;

// x = k pi/2 + r with |r| <= pi/4 (plus an ulp); returns r and the quadrant k mod 4.
template <int F>
Fixed<F> reduce_half_pi(Fixed<F> x, int& quadrant) {
  // |k| = round(|x| 2/pi), by a multiply with the 62-bit 2/pi (no division): its rounding only moves r
  // a fraction of an ulp past pi/4. |x| 2/pi < 2^63 ulp, so the F-bit quotient fits in 64 bits.
  const std::uint64_t turns = shift_right(mul_u64(magnitude(x.raw()), kTwoOverPiQ62), 62).lo;
  const auto k_mag = static_cast<std::int64_t>((turns >> F) + ((turns >> (F - 1)) & 1u));
  const std::int64_t k = x.raw() < 0 ? -k_mag : k_mag;
  // r = x - k * pi/2 with the 62-bit constant, so the product adds at most half an ulp.
  const U128 prod = mul_u64(static_cast<std::uint64_t>(k_mag), kHalfPiQ62);
  const U128 scaled = shift_right(add(prod, std::uint64_t{1} << (62 - F - 1)), 62 - F);
  const auto k_half_pi = static_cast<std::int64_t>(scaled.lo);
  quadrant = static_cast<int>(k & 3);
  return Fixed<F>::from_raw(x.raw() - (k < 0 ? -k_half_pi : k_half_pi));
}

// sin(r), cos(r) for |r| <= pi/4 + ulp: Taylor to r^13 and r^14 (truncation below 1e-14).
template <int F>
Fixed<F> sin_reduced(Fixed<F> r) {
  const Fixed<F> r2 = r * r;
  Fixed<F> p = Fixed<F>::from_double(-1.0 / 6227020800.0);  // -1/13!
  p = Fixed<F>::from_double(1.0 / 39916800.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 362880.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 5040.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 120.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 6.0) + r2 * p;
  return r - r * r2 * p;
}

template <int F>
Fixed<F> cos_reduced(Fixed<F> r) {
  const Fixed<F> r2 = r * r;
  Fixed<F> p = Fixed<F>::from_double(1.0 / 87178291200.0);  // 1/14!
  p = Fixed<F>::from_double(-1.0 / 479001600.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 3628800.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 40320.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 720.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 24.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 2.0) + r2 * p;
  return Fixed<F>(1) - r2 * p;
}

template <int F>
Fixed<F> sin_of_quadrant(Fixed<F> r, int quadrant) {
  switch (quadrant) {
    case 0: return sin_reduced(r);
    case 1: return cos_reduced(r);
    case 2: return -sin_reduced(r);
    default: return -cos_reduced(r);
  }
}

}  // namespace fixed_detail

template <int F>
Fixed<F> sin(Fixed<F> x) {
  int q = 0;
  const Fixed<F> r = fixed_detail::reduce_half_pi(x, q);
  return fixed_detail::sin_of_quadrant(r, q);
}

template <int F>
Fixed<F> cos(Fixed<F> x) {
  int q = 0;
  const Fixed<F> r = fixed_detail::reduce_half_pi(x, q);
  return fixed_detail::sin_of_quadrant(r, (q + 1) & 3);
}

template <int F>
struct ScalarTraits<Fixed<F>> {
  using Q = Fixed<F>;
  static constexpr bool kHasExponent = false;
  static constexpr Q from_double(double v) { return Q::from_double(v); }
  static constexpr double to_double(Q v) { return v.to_double(); }
  static Q sqrt(Q x) { return ntoa::sqrt(x); }
  static Q sin(Q x) { return ntoa::sin(x); }
  static Q cos(Q x) { return ntoa::cos(x); }
  static Q abs(Q x) { return ntoa::abs(x); }
  static constexpr bool is_finite(Q) { return true; }  // every bit pattern is a number
  // Nearest integer, ties toward +infinity (integer-only).
  static constexpr std::int64_t round_to_int(Q x) { return (x.raw() >> F) + ((x.raw() >> (F - 1)) & 1); }
  // Binary fixed-point wire values (bits <= F): a shift of the raw value, rounded like round_to_int.
  static constexpr Q from_binary_fraction(std::int64_t raw, int bits) { return Q::from_raw(raw * (std::int64_t{1} << (F - bits))); }
  static constexpr std::int64_t to_binary_fraction(Q x, int bits) {
    return bits == F ? x.raw() : (x.raw() >> (F - bits)) + ((x.raw() >> (F - bits - 1)) & 1);
  }
  static constexpr Q epsilon() { return Q::epsilon(); }
  static bool saturation_occurred() { return Q::saturation_occurred(); }
  static void clear_saturation() { Q::clear_saturation(); }
};

using Q32 = Fixed<32>;

}  // namespace ntoa
