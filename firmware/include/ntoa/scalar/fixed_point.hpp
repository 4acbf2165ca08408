// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/fixed_point.hpp - a Q-format fixed-point scalar for controllers without an FPU: 64-bit
// two's-complement storage with FracBits fractional bits (default Q31.32: range +-2^31, resolution
// 2^-32 = 2.3e-10), integer-only arithmetic, no undefined behaviour.
//
// Safe by construction: integers convert implicitly and exactly (saturating beyond +-2^31), floating-point
// values only through from_double() or lit<Q32>() (Q32 x = 0.5 and Q32(3) * 0.5 do not compile:
// tests/compile_fail), and every value is in the symmetric range [-(2^63 - 1), 2^63 - 1]: from_raw()
// clamps -2^63 (raising the flag), so negation, magnitudes and division are defined for every value.
//
// Rules (docs/math.md, "Fixed point"):
// - Rounding: every operation rounds to nearest, ties toward +infinity (add half an ulp, then floor).
// - Overflow saturates to the largest or smallest value and sets a sticky flag (saturation_occurred()),
//   which the controller reports; it is cleared only by clear_saturation().
// - Division by zero saturates toward the sign of the dividend (0 / 0 gives 0) and sets the flag.
// - Products use exact 128-bit intermediates built from 32x32->64 multiplies, quotients 64-bit divisions
//   (a few per quotient), so the type needs no __int128 (Cortex-M0/M3 builds).
// - On Thumb-2 M-profile cores (Cortex-M3/M4/M7) sums, differences and Q31.32 products of values in
//   [-1, 1) run as a few lines of assembly (fixed_detail::thumb2); every other build, and constant
//   evaluation, uses the portable definitions (add_raw_portable, mul_raw_portable), which are also the
//   reference the on-target kernel check compares the assembly against.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "ntoa/compiler.hpp"
#include "ntoa/scalar/fixed_arith.hpp"
#include "ntoa/scalar/fixed_thumb2.hpp"

namespace ntoa {

// Which implementation this build's Q31.32 arithmetic uses (the self-tests print it).
inline constexpr const char* kFixedKernels = NTOA_FIXED_THUMB2 ? "thumb2" : "portable";

template <int FracBits = 32>
class Fixed {
  static_assert(FracBits > 0 && FracBits < 62, "FracBits must leave room for sign and integer bits");

 public:
  static constexpr int kFracBits = FracBits;
  static constexpr std::int64_t kOne = std::int64_t{1} << FracBits;
  static constexpr std::int64_t kMaxRaw = std::numeric_limits<std::int64_t>::max();
  static constexpr std::int64_t kMinRaw = -kMaxRaw;  // symmetric range: -min is always representable

  constexpr Fixed() = default;
  // From an integer of at most 64 bits, exactly (Eigen writes Scalar(0), Scalar(1), Scalar(2)); beyond
  // +-2^31 it saturates. Not from bool.
  template <typename Integer, std::enable_if_t<std::is_integral_v<Integer> && !std::is_same_v<Integer, bool> &&
                                                   sizeof(Integer) <= sizeof(std::int64_t),
                                               int> = 0>
  // cppcheck-suppress noExplicitConstructor ; implicit by design: Eigen's generic code writes Scalar(0) and 0
  constexpr Fixed(Integer v) : raw_(from_integer(v)) {}  // NOLINT: implicit by design
  // Not from floating point: a conversion has to be asked for by name (from_double, lit<Q32>).
  template <typename Floating, std::enable_if_t<std::is_floating_point_v<Floating>, int> = 0>
  Fixed(Floating) = delete;
  // The value raw * 2^-FracBits; -2^63, outside the symmetric range, becomes lowest() and raises the flag.
  static constexpr Fixed from_raw(std::int64_t raw) {
    return raw == std::numeric_limits<std::int64_t>::min() ? report_saturation(lowest()) : of_raw(raw);
  }
  // Rounded to nearest (ties toward +infinity), saturated; NaN gives 0 and raises the flag. constexpr:
  // literals convert at compile time. Integer-only (the IEEE-754 fields, shifted), so a fixed-point image
  // links no soft-float arithmetic for the conversions its configuration does at run time; those (values
  // not known to the compiler) share one out-of-line copy.
  NTOA_ALWAYS_INLINE static constexpr Fixed from_double(double v) {
    if (__builtin_is_constant_evaluated() || __builtin_constant_p(v)) return of_raw(raw_from_double(v));
    return of_raw(raw_from_double_at_run_time(v));
  }
  constexpr double to_double() const { return static_cast<double>(raw_) / static_cast<double>(kOne); }
  constexpr std::int64_t raw() const { return raw_; }

  static constexpr Fixed max() { return of_raw(kMaxRaw); }
  static constexpr Fixed lowest() { return of_raw(kMinRaw); }
  static constexpr Fixed epsilon() { return of_raw(1); }

  // Sticky saturation flag, shared by all values of this format (one control core per image).
  static bool saturation_occurred() { return flag(); }
  static void clear_saturation() { flag() = false; }
  static void raise_saturation() { flag() = true; }
  // Returns v and raises the flag (outside constant evaluation): for results that had to be clamped.
  static constexpr Fixed report_saturation(Fixed v) {
    if (!__builtin_is_constant_evaluated()) flag() = true;
    return v;
  }

  friend constexpr Fixed operator+(Fixed a, Fixed b) {
#if NTOA_FIXED_THUMB2
    std::int64_t r = 0;
    if (!__builtin_is_constant_evaluated())
      return fixed_detail::thumb2::add(a.raw_, b.raw_, r) ? of_raw(r) : saturated_toward(a);
#endif
    return of_raw(add_raw_portable(a.raw_, b.raw_));
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) {
#if NTOA_FIXED_THUMB2
    std::int64_t r = 0;
    if (!__builtin_is_constant_evaluated())
      return fixed_detail::thumb2::subtract(a.raw_, b.raw_, r) ? of_raw(r) : saturated_toward(a);
#endif
    return of_raw(add_raw_portable(a.raw_, -b.raw_));
  }
  friend constexpr Fixed operator-(Fixed a) { return of_raw(-a.raw_); }  // symmetric range: no overflow
  // Products and quotients go through out-of-line functions on the raw values: the 64-bit operands and
  // the result then travel in registers (AAPCS returns a Fixed through memory), and the code exists once.
  friend constexpr Fixed operator*(Fixed a, Fixed b) { return of_raw(mul_raw(a.raw_, b.raw_)); }
  friend constexpr Fixed operator/(Fixed a, Fixed b) { return of_raw(div_raw(a.raw_, b.raw_)); }
  Fixed& operator+=(Fixed b) { return *this = *this + b; }
  Fixed& operator-=(Fixed b) { return *this = *this - b; }
  Fixed& operator*=(Fixed b) { return *this = *this * b; }
  Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

 private:
  struct RawTag {};
  constexpr Fixed(std::int64_t raw, RawTag) : raw_(raw) {}
  // For results the operations have already brought into the symmetric range.
  static constexpr Fixed of_raw(std::int64_t raw) { return Fixed(raw, RawTag{}); }

  static bool& flag() {
    static bool occurred = false;
    return occurred;
  }
  template <typename Integer>
  static constexpr std::int64_t from_integer(Integer v) {
    constexpr std::int64_t limit = kMaxRaw >> FracBits;
    if constexpr (std::is_signed_v<Integer>) {
      if (static_cast<std::int64_t>(v) < -limit) return report_saturation(lowest()).raw_;
      if (static_cast<std::int64_t>(v) > limit) return report_saturation(max()).raw_;
    } else {
      if (static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(limit)) return report_saturation(max()).raw_;
    }
    return static_cast<std::int64_t>(v) * kOne;
  }

  NTOA_ALWAYS_INLINE static constexpr std::int64_t raw_from_double(double v) {
    const auto bits = __builtin_bit_cast(std::uint64_t, v);
    const bool negative = (bits >> 63) != 0;
    const int exponent = static_cast<int>((bits >> 52) & 0x7FFu);
    const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
    if (exponent == 0x7FF && fraction != 0) return report_saturation(of_raw(0)).raw_;  // NaN has no fixed-point value
    if (exponent == 0x7FF) return saturated(negative);                                 // +-Inf
    // |v| = mantissa 2^(exponent - 1075), so |raw| = mantissa 2^shift before rounding.
    const std::uint64_t mantissa = exponent == 0 ? fraction : fraction | (std::uint64_t{1} << 52);
    const int shift = (exponent == 0 ? 1 : exponent) - 1075 + FracBits;
    if (shift >= 0)
      return shift > 10 ? saturated(negative) : with_sign(mantissa << shift, negative);  // 2^63 and up saturate
    if (shift < -54) return 0;                                                           // below a quarter ulp
    const int drop = -shift;
    const std::uint64_t kept = mantissa >> drop;
    const std::uint64_t rest = mantissa & ((std::uint64_t{1} << drop) - 1), half = std::uint64_t{1} << (drop - 1);
    return with_sign(kept + ((negative ? rest > half : rest >= half) ? 1u : 0u), negative);
  }
  NTOA_NOINLINE static std::int64_t raw_from_double_at_run_time(double v) { return raw_from_double(v); }

 public:
  // The portable definitions (see the file comment).
  // a + b, saturated: a wrapped sum toward the sign of a, -2^63 (outside the symmetric range) to lowest().
  static constexpr std::int64_t add_raw_portable(std::int64_t a, std::int64_t b) {
    std::int64_t r = 0;
    if (__builtin_add_overflow(a, b, &r) || r < kMinRaw) return saturated_toward(of_raw(a)).raw_;
    return r;
  }
  // round(a b / 2^FracBits), saturated.
  static constexpr std::int64_t mul_raw_portable(std::int64_t a, std::int64_t b) {
    if constexpr (FracBits == 32) {
      if (fixed_detail::within_unit_q32(a) && fixed_detail::within_unit_q32(b))
        return fixed_detail::mul_q32_within_unit(a, b);
      return mul_q32_general(a, b);
    }
    return mul_raw_any(a, b);
  }
  // The Q31.32 product of operands not both within [-1, 1): one of them within takes one more multiply.
  static constexpr std::int64_t mul_q32_general(std::int64_t a, std::int64_t b) {
    if (fixed_detail::within_unit_q32(a) && !fixed_detail::high_word_is_min(b))
      return fixed_detail::mul_q32_unit_by_any(a, b);
    if (fixed_detail::within_unit_q32(b) && !fixed_detail::high_word_is_min(a))
      return fixed_detail::mul_q32_unit_by_any(b, a);
    return mul_raw_any(a, b);
  }

 private:
  static constexpr Fixed saturated_toward(Fixed a) { return report_saturation(a.raw_ > 0 ? max() : lowest()); }

  // Q31.32 operands in [-1, 1) take the short path (most products of the controller: one multiply
  // instruction and no sign handling).
  static constexpr std::int64_t mul_raw(std::int64_t a, std::int64_t b) {
#if NTOA_FIXED_THUMB2
    if constexpr (FracBits == 32) {
      if (!__builtin_is_constant_evaluated()) return fixed_detail::thumb2::mul_q32(a, b);
    }
#endif
    return mul_raw_out_of_line(a, b);
  }
  NTOA_NOINLINE static constexpr std::int64_t mul_raw_out_of_line(std::int64_t a, std::int64_t b) {
    return mul_raw_portable(a, b);
  }
  static constexpr std::int64_t mul_raw_any(std::int64_t a, std::int64_t b) {
    const bool negative = (a < 0) != (b < 0);
    const std::uint64_t ma = fixed_detail::magnitude(a), mb = fixed_detail::magnitude(b);
    if constexpr (FracBits == 32) {
      return with_sign(fixed_detail::mul_q32_magnitudes(ma, mb, negative), negative);
    } else {
      return from_scaled_magnitude(fixed_detail::mul_u64(ma, mb), negative, FracBits);
    }
  }

  // round(a 2^FracBits / b), saturated; b = 0 saturates toward the sign of a (0 / 0 = 0).
  NTOA_NOINLINE static constexpr std::int64_t div_raw(std::int64_t a, std::int64_t b) {
    if (b == 0) return report_saturation(a == 0 ? Fixed(0) : (a > 0 ? max() : lowest())).raw_;
    const bool negative = (a < 0) != (b < 0);
    const std::uint64_t d = fixed_detail::magnitude(b);
    std::uint64_t q = 0, rem = 0;
    if (!fixed_detail::div_scaled(fixed_detail::magnitude(a), d, FracBits, q, rem)) return saturated(negative);
    // Nearest, ties toward +infinity: a positive quotient rounds its magnitude up from half (2 rem >= d),
    // a negative one only above half (2 rem > d). rem < d < 2^63, so 2 rem cannot overflow.
    const std::uint64_t twice_rem = rem << 1;
    if (negative ? twice_rem > d : twice_rem >= d) ++q;
    return with_sign(q, negative);
  }

  static constexpr std::int64_t saturated(bool negative) { return report_saturation(negative ? lowest() : max()).raw_; }
  // A magnitude with its sign, saturated.
  static constexpr std::int64_t with_sign(std::uint64_t magnitude, bool negative) {
    if (magnitude > static_cast<std::uint64_t>(kMaxRaw)) return saturated(negative);
    const auto m = static_cast<std::int64_t>(magnitude);
    return negative ? -m : m;
  }

  // magnitude p / 2^shift, rounded to nearest (ties up in magnitude for positives, toward +inf overall),
  // with sign, saturated.
  static constexpr std::int64_t from_scaled_magnitude(fixed_detail::U128 p, bool negative, int shift) {
    // Round half toward +infinity: for a negative result, ties go toward zero in magnitude.
    const std::uint64_t half = (std::uint64_t{1} << (shift - 1)) - (negative ? 1u : 0u);
    const fixed_detail::U128 q = fixed_detail::shift_right(fixed_detail::add(p, half), shift);
    return q.hi != 0 ? saturated(negative) : with_sign(q.lo, negative);
  }

  std::int64_t raw_ = 0;
};

#if NTOA_FIXED_THUMB2
// The general Q31.32 product, the target of fixed_detail::thumb2::mul_q32's branch (a C name for the
// assembly; `used`: emitted wherever this header is, although no C++ code calls it).
extern "C" [[gnu::used]] inline std::int64_t ntoa_q32_mul_general(std::int64_t a, std::int64_t b) {
  return Fixed<32>::mul_q32_general(a, b);
}
#endif

}  // namespace ntoa
