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
  static constexpr Float from_double(double value) { return static_cast<Float>(value); }
  static constexpr double to_double(Float value) { return static_cast<double>(value); }
  static Float sqrt(Float x) { return std::sqrt(x); }
  static Float sin(Float x) { return std::sin(x); }
  static Float cos(Float x) { return std::cos(x); }
  static Float abs(Float x) { return std::fabs(x); }
  static bool is_finite(Float x) { return std::isfinite(x); }
  // Nearest integer (the wire encoders); the caller keeps x within the int64 range.
  static std::int64_t round_to_int(Float x) { return static_cast<std::int64_t>(std::llround(x)); }
  // Binary fixed-point wire values: raw * 2^-bits and back (nearest). Exact in double for |raw| < 2^53.
  static Float from_binary_fraction(std::int64_t raw, int bits) { return std::ldexp(static_cast<Float>(raw), -bits); }
  static std::int64_t to_binary_fraction(Float x, int bits) { return static_cast<std::int64_t>(std::llround(std::ldexp(x, bits))); }
  // Machine epsilon: spacing of the scalar at 1.0. Tolerances (SVD stopping, rank) are multiples of it.
  static constexpr Float epsilon() { return std::numeric_limits<Float>::epsilon(); }
};
}  // namespace detail

template <>
struct ScalarTraits<double> : detail::FloatingScalarTraits<double> {};
template <>
struct ScalarTraits<float> : detail::FloatingScalarTraits<float> {};

// Short spellings used inside the algorithms: ntoa::math::sqrt(x) etc. resolve through ScalarTraits.
namespace math {
template <typename Scalar>
Scalar sqrt(Scalar x) { return ScalarTraits<Scalar>::sqrt(x); }
template <typename Scalar>
Scalar sin(Scalar x) { return ScalarTraits<Scalar>::sin(x); }
template <typename Scalar>
Scalar cos(Scalar x) { return ScalarTraits<Scalar>::cos(x); }
template <typename Scalar>
Scalar abs(Scalar x) { return ScalarTraits<Scalar>::abs(x); }
template <typename Scalar>
bool is_finite(Scalar x) { return ScalarTraits<Scalar>::is_finite(x); }
template <typename Scalar>
constexpr Scalar epsilon() { return ScalarTraits<Scalar>::epsilon(); }
template <typename Scalar>
constexpr Scalar pi() { return ScalarTraits<Scalar>::from_double(3.14159265358979323846); }
}  // namespace math

// A compile-time literal in the algorithm's scalar type: lit<Scalar>(0.5).
template <typename Scalar>
constexpr Scalar lit(double value) { return ScalarTraits<Scalar>::from_double(value); }

template <typename Scalar>
constexpr double to_double(Scalar value) { return ScalarTraits<Scalar>::to_double(value); }

}  // namespace ntoa
