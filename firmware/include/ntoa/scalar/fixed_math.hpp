// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/fixed_math.hpp - the math the algorithms need, for the Q-format scalar, integer-only:
// sqrt (exact integer square root, rounded; Newton steps from a 32-bit estimate), sin and cos
// (Cody-Waite reduction by pi/2 with a 62-bit constant, then Taylor polynomials on [-pi/4, pi/4]), abs;
// and the ScalarTraits specialisation that routes every algorithm's math here. Maximum errors are measured
// by tests/firmware/fixed_point_test.cpp and listed in docs/math.md.
#pragma once

#include "ntoa/scalar/fixed_point.hpp"
#include "ntoa/scalar/scalar_traits.hpp"

namespace ntoa {

namespace fixed_detail {

// floor(sqrt(t)) to within one, for 2^30 <= t < 2^32: Newton's iteration with 32-bit divisions (one
// UDIV each on ARMv7-M) from a linear seed within 8 % of the root; two steps already land within one
// (checked over the whole range in tests/firmware/fixed_point_test.cpp), the third is margin. The result
// lies in [2^15, 2^16).
constexpr std::uint32_t isqrt_u32_approx(std::uint32_t t) {
  std::uint32_t y = (t >> 17) + (t >> 19) + 0x5C00u;
  for (int i = 0; i < 3; ++i) y = (y + t / y) >> 1;
  return y > 0xFFFFu ? 0xFFFFu : y;
}

// floor(sqrt(n)) for n = x 2^32, 0 < x < 2^63 (so the root is below 2^48), and n - root^2 in remainder.
// The top 64 bits of n, normalised by an even shift 2k, give the top 32 bits of the root: 16 from
// isqrt_u32_approx, 32 after one Newton step whose division by a 16-bit divisor is two 32-bit divisions.
// One full-width Newton step (x 2^32 / y by div_scaled) then leaves the root at most one above the
// truncated one (Newton from any start lands at or above it), and a bounded correction makes it exact.
constexpr std::uint64_t isqrt_scaled_q32(std::uint64_t x, std::uint64_t& remainder) {
  const U128 n{x >> 32, x << 32};
  const int zeros = n.hi != 0 ? leading_zeros(n.hi) : 64 + leading_zeros(n.lo);
  const int k = zeros / 2;  // n << 2k has its top bit at position 127 or 126
  const U128 normalised = 2 * k >= 64 ? U128{n.lo << (2 * k - 64), 0} : (k == 0 ? n : shift_left(n, 2 * k));
  const std::uint64_t m = normalised.hi;  // in [2^62, 2^64)
  const auto t = static_cast<std::uint32_t>(m >> 32);
  const std::uint32_t y16 = isqrt_u32_approx(t);
  // floor(m / (y16 2^16)) as a 48-bit by 16-bit long division in two 32-bit steps.
  const std::uint32_t q1 = t / y16, r1 = t % y16;
  const std::uint32_t q0 = ((r1 << 16) | static_cast<std::uint32_t>((m >> 16) & 0xFFFFu)) / y16;
  const std::uint64_t y32 =
      ((static_cast<std::uint64_t>(y16) << 16) + (static_cast<std::uint64_t>(q1) << 16) + q0) >> 1;
  // sqrt(n) = sqrt(n << 2k) / 2^k, and sqrt(n << 2k) is about y32 2^32.
  std::uint64_t y = k <= 32 ? y32 << (32 - k) : y32 >> (k - 32);
  std::uint64_t quotient = 0, unused = 0;
  div_scaled(x, y, 32, quotient, unused);  // cannot fail: x / y < 2^31 for y near sqrt(x 2^32)
  y = (y + quotient) >> 1;
  U128 square = mul_u64(y, y);
  for (int i = 0; i < 4 && (square.hi > n.hi || (square.hi == n.hi && square.lo > n.lo)); ++i) {
    const std::uint64_t step = 2 * y - 1;  // y^2 - (y - 1)^2
    square = {square.hi - (square.lo < step ? 1u : 0u), square.lo - step};
    --y;
  }
  remainder = n.lo - square.lo;  // n - y^2 <= 2 y < 2^49: the low words alone give it
  return y;
}

// raw(sqrt(x)) = round(sqrt(raw(x) 2^32)), out of line (operand and result in registers).
NTOA_NOINLINE inline std::int64_t sqrt_raw_q32(std::int64_t raw) {
  if (raw < 0) return Fixed<32>::report_saturation(Fixed<32>(0)).raw();
  if (raw == 0) return 0;
  std::uint64_t rem = 0;
  std::uint64_t root = isqrt_scaled_q32(static_cast<std::uint64_t>(raw), rem);
  if (rem > root) ++root;  // n >= (root + 1/2)^2 exactly when n - root^2 > root
  return static_cast<std::int64_t>(root);
}

}  // namespace fixed_detail

template <int F>
constexpr Fixed<F> abs(Fixed<F> x) {
  return x.raw() < 0 ? -x : x;
}

// sqrt(x) rounded to nearest; sqrt of a negative value returns 0 and sets the saturation flag.
template <int F>
Fixed<F> sqrt(Fixed<F> x) {
  static_assert(F == 32, "the square root is written for Q31.32");
  return Fixed<F>::from_raw(fixed_detail::sqrt_raw_q32(x.raw()));
}

// |x| <= ulps eps (1 + sqrt(alpha beta)) for alpha, beta >= 0, without a square root in the common case:
// with X = |x| - ulps (in ulp) the test is X <= ulps sqrt(A B) / 2^32 on the raw values, that is
// X^2 <= floor(ulps^2 A B / 2^64) (X^2 is an integer), decided exactly in integers when X < 2^31 and the
// bound fits 64 bits; otherwise (|x| near 1 or beyond) by the square roots. The Jacobi SVD's orthogonality
// test in fixed point (jacobi_svd.hpp).
template <int F>
bool abs_within_ulps_of_geometric_mean(Fixed<F> x, Fixed<F> alpha, Fixed<F> beta, std::uint32_t ulps) {
  static_assert(F == 32, "the test is written for Q31.32");
  const std::uint64_t magnitude_x = fixed_detail::magnitude(x.raw());
  if (magnitude_x <= ulps) return true;
  if (alpha.raw() <= 0 || beta.raw() <= 0) return false;
  const std::uint64_t excess = magnitude_x - ulps;
  const fixed_detail::U128 ab =
      fixed_detail::mul_u64(static_cast<std::uint64_t>(alpha.raw()), static_cast<std::uint64_t>(beta.raw()));
  const std::uint64_t ulps_sq = std::uint64_t{ulps} * ulps;
  if (excess >= (std::uint64_t{1} << 31) || ab.hi >= (std::uint64_t{1} << 32) || ulps_sq >= (std::uint64_t{1} << 31)) {
    const Fixed<F> tolerance =
        Fixed<F>::from_raw(static_cast<std::int64_t>(ulps)) * (Fixed<F>(1) + sqrt(alpha) * sqrt(beta));
    return abs(x) <= tolerance;
  }
  const std::uint64_t bound = ulps_sq * ab.hi + fixed_detail::mul_u64(ab.lo, ulps_sq).hi;
  return excess * excess <= bound;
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

// sin(r), cos(r) for |r| <= pi/4 + ulp: Taylor to r^11 and r^12 (truncation below 7e-12 = 0.03 ulp:
// (pi/4)^13 / 13! and (pi/4)^14 / 14!).
template <int F>
Fixed<F> sin_reduced(Fixed<F> r, Fixed<F> r2) {
  Fixed<F> p = Fixed<F>::from_double(1.0 / 39916800.0);  // 1/11!
  p = Fixed<F>::from_double(-1.0 / 362880.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 5040.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 120.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 6.0) + r2 * p;
  return r - r * r2 * p;
}

template <int F>
Fixed<F> cos_reduced(Fixed<F> r2) {
  Fixed<F> p = Fixed<F>::from_double(-1.0 / 479001600.0);  // -1/12!
  p = Fixed<F>::from_double(1.0 / 3628800.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 40320.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 720.0) + r2 * p;
  p = Fixed<F>::from_double(-1.0 / 24.0) + r2 * p;
  p = Fixed<F>::from_double(1.0 / 2.0) + r2 * p;
  return Fixed<F>(1) - r2 * p;
}

// sin(k pi/2 + r) in terms of r: sin r, cos r, -sin r, -cos r for k = 0, 1, 2, 3 (mod 4); cos(k pi/2 + r)
// is sin((k + 1) pi/2 + r).
struct QuadrantSine {
  bool from_cosine;
  bool negated;
};
constexpr QuadrantSine sine_of_quadrant(int quadrant) { return {(quadrant & 1) != 0, (quadrant & 2) != 0}; }

template <int F>
Fixed<F> signed_as(QuadrantSine m, Fixed<F> v) {
  return m.negated ? -v : v;
}

template <int F>
Fixed<F> sin_of_quadrant(Fixed<F> r, int quadrant) {
  const Fixed<F> r2 = r * r;
  const QuadrantSine m = sine_of_quadrant(quadrant);
  return signed_as(m, m.from_cosine ? cos_reduced(r2) : sin_reduced(r, r2));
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
  return fixed_detail::sin_of_quadrant(r, q + 1);
}

// sin(x) and cos(x) from one reduction and one r^2, each the same value sin() and cos() return.
template <int F>
void sin_cos(Fixed<F> x, Fixed<F>& sine, Fixed<F>& cosine) {
  int q = 0;
  const Fixed<F> r = fixed_detail::reduce_half_pi(x, q);
  const Fixed<F> r2 = r * r;
  const Fixed<F> s = fixed_detail::sin_reduced(r, r2), c = fixed_detail::cos_reduced(r2);
  const fixed_detail::QuadrantSine for_sine = fixed_detail::sine_of_quadrant(q),
                                   for_cosine = fixed_detail::sine_of_quadrant(q + 1);
  sine = fixed_detail::signed_as(for_sine, for_sine.from_cosine ? c : s);
  cosine = fixed_detail::signed_as(for_cosine, for_cosine.from_cosine ? c : s);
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
  static void sin_cos(Q x, Q& s, Q& c) { ntoa::sin_cos(x, s, c); }
  static Q abs(Q x) { return ntoa::abs(x); }
  // The fraction bits cleared: the largest integer at or below x (two's complement).
  static constexpr Q floor(Q x) { return Q::from_raw(x.raw() & ~((std::int64_t{1} << F) - 1)); }
  static constexpr bool is_finite(Q) { return true; }  // every bit pattern is a number
  // Nearest integer, ties toward +infinity (integer-only).
  static constexpr std::int64_t round_to_int(Q x) { return (x.raw() >> F) + ((x.raw() >> (F - 1)) & 1); }
  // Binary fixed-point wire values raw * 2^-bits, 0 <= bits < 63: a shift of the raw value, rounded like
  // round_to_int, saturated where the value does not fit (Q or int64); other bit counts give 0 and raise
  // the flag.
  static constexpr Q from_binary_fraction(std::int64_t raw, int bits) {
    if (bits < 0 || bits > 62) return Q::report_saturation(Q(0));
    if (bits > F) return Q::from_raw(shift_right_rounded(raw, bits - F));
    std::int64_t scaled = 0;
    if (__builtin_mul_overflow(raw, std::int64_t{1} << (F - bits), &scaled))
      return Q::report_saturation(raw > 0 ? Q::max() : Q::lowest());
    return Q::from_raw(scaled);
  }
  static constexpr std::int64_t to_binary_fraction(Q x, int bits) {
    if (bits < 0 || bits > 62) return Q::report_saturation(Q(0)).raw();
    if (bits <= F) return shift_right_rounded(x.raw(), F - bits);
    std::int64_t scaled = 0;
    if (__builtin_mul_overflow(x.raw(), std::int64_t{1} << (bits - F), &scaled)) {
      return Q::report_saturation(x).raw() > 0 ? Q::kMaxRaw : Q::kMinRaw;
    }
    return scaled;
  }
  static constexpr Q epsilon() { return Q::epsilon(); }
  static bool saturation_occurred() { return Q::saturation_occurred(); }
  static void clear_saturation() { Q::clear_saturation(); }
  static void raise_saturation() { Q::raise_saturation(); }

 private:
  // v / 2^s rounded to nearest, ties toward +infinity, for 0 <= s < 63 (|v >> s| < 2^62 for s > 0: the
  // rounding bit cannot overflow).
  static constexpr std::int64_t shift_right_rounded(std::int64_t v, int s) {
    if (s == 0) return v;
    return (v >> s) + ((v >> (s - 1)) & 1);
  }
};

using Q32 = Fixed<32>;

}  // namespace ntoa
