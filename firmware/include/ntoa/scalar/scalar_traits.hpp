// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/scalar_traits.hpp - the single point through which every algorithm reaches the math of its
// scalar type (sqrt, sin, cos, abs, epsilon, literals). Algorithms never call std:: math on a Scalar
// directly, so a Q-format fixed-point type only has to specialise ScalarTraits to run all of them.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace ntoa {

// Primary template is declared, not defined: an unsupported scalar fails to compile here, by name.
template <typename Scalar>
struct ScalarTraits;

namespace detail {
template <typename Float>
struct FloatingScalarTraits {
  // Floating types square small numbers without losing them; fixed-point types do not (see JacobiSvd).
  static constexpr bool kHasExponent = true;
  // Floating types overflow to Inf (caught as non-finite), they never saturate.
  static bool saturation_occurred() { return false; }
  static void clear_saturation() {}
  static void raise_saturation() {}
  static constexpr Float from_double(double value) { return static_cast<Float>(value); }
  static constexpr double to_double(Float value) { return static_cast<double>(value); }
  static Float sqrt(Float x) { return std::sqrt(x); }
  static Float floor(Float x) { return std::floor(x); }
  static Float sin(Float x) { return std::sin(x); }
  static Float cos(Float x) { return std::cos(x); }
  static void sin_cos(Float x, Float& s, Float& c) {
    s = std::sin(x);
    c = std::cos(x);
  }
  static Float abs(Float x) { return std::fabs(x); }
  static bool is_finite(Float x) { return std::isfinite(x); }
  // Nearest integer, ties away from zero (the wire encoders); the caller keeps x within the int64 range.
  // Values within +-2^31 take one 32-bit conversion (VCVT on an FPU); llround would go through a
  // 64-bit conversion that libgcc builds from soft-float double arithmetic on a single-precision core.
  static std::int64_t round_to_int(Float x) {
    constexpr Float k2p31 = static_cast<Float>(2147483648.0);
    if (!(x > -k2p31 && x < k2p31)) return static_cast<std::int64_t>(std::llround(x));
    const auto whole = static_cast<std::int32_t>(x);       // toward zero
    const Float fraction = x - static_cast<Float>(whole);  // exact in binary floating point
    return std::int64_t{whole} + (fraction >= static_cast<Float>(0.5) ? 1 : 0) -
           (fraction <= static_cast<Float>(-0.5) ? 1 : 0);
  }
  // Binary fixed-point wire values: raw * 2^-bits and back (nearest), 0 <= bits < 63. Scaling by a power
  // of two is exact; the int64 -> Float conversion rounds only where raw has more bits than the mantissa.
  static Float from_binary_fraction(std::int64_t raw, int bits) {
    return static_cast<Float>(raw) * (static_cast<Float>(1) / power_of_two(bits));
  }
  static std::int64_t to_binary_fraction(Float x, int bits) { return round_to_int(x * power_of_two(bits)); }
  // Machine epsilon: spacing of the scalar at 1.0. Tolerances (SVD stopping, rank) are multiples of it.
  static constexpr Float epsilon() { return std::numeric_limits<Float>::epsilon(); }

 private:
  static constexpr Float power_of_two(int bits) { return static_cast<Float>(std::uint64_t{1} << bits); }
};
}  // namespace detail

template <>
struct ScalarTraits<double> : detail::FloatingScalarTraits<double> {};
template <>
struct ScalarTraits<float> : detail::FloatingScalarTraits<float> {};

// Short spellings used inside the algorithms: ntoa::math::sqrt(x) etc. resolve through ScalarTraits.
namespace math {
template <typename Scalar>
Scalar sqrt(Scalar x) {
  return ScalarTraits<Scalar>::sqrt(x);
}
template <typename Scalar>
Scalar sin(Scalar x) {
  return ScalarTraits<Scalar>::sin(x);
}
template <typename Scalar>
Scalar cos(Scalar x) {
  return ScalarTraits<Scalar>::cos(x);
}
template <typename Scalar>
void sin_cos(Scalar x, Scalar& s, Scalar& c) {
  ScalarTraits<Scalar>::sin_cos(x, s, c);
}
template <typename Scalar>
Scalar abs(Scalar x) {
  return ScalarTraits<Scalar>::abs(x);
}
template <typename Scalar>
Scalar floor(Scalar x) {
  return ScalarTraits<Scalar>::floor(x);
}
template <typename Scalar>
bool is_finite(Scalar x) {
  return ScalarTraits<Scalar>::is_finite(x);
}
template <typename Scalar>
constexpr Scalar epsilon() {
  return ScalarTraits<Scalar>::epsilon();
}
template <typename Scalar>
constexpr Scalar pi() {
  return ScalarTraits<Scalar>::from_double(3.14159265358979323846);
}
}  // namespace math

// A compile-time literal in the algorithm's scalar type: lit<Scalar>(0.5).
template <typename Scalar>
constexpr Scalar lit(double value) {
  return ScalarTraits<Scalar>::from_double(value);
}

template <typename Scalar>
constexpr double to_double(Scalar value) {
  return ScalarTraits<Scalar>::to_double(value);
}

// A duration in microseconds as seconds in the algorithm's scalar: whole milliseconds and the rest apart,
// so that no Scalar (Q31.32 included) overflows on a long one. For durations below 2^31 ms.
template <typename Scalar>
Scalar seconds_of_us(std::uint64_t us) {
  const Scalar ms = Scalar(static_cast<int>(us / 1000u)) + Scalar(static_cast<int>(us % 1000u)) / Scalar(1000);
  return ms / Scalar(1000);
}

}  // namespace ntoa
