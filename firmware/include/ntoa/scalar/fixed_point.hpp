// ntoa/scalar/fixed_point.hpp - a Q-format fixed-point scalar for controllers without an FPU: 64-bit
// two's-complement storage with FracBits fractional bits (default Q31.32: range +-2^31, resolution
// 2^-32 = 2.3e-10), integer-only arithmetic, no undefined behaviour.
//
// Rules (docs/math.md, "Fixed point"):
// - Rounding: every operation rounds to nearest, ties toward +infinity (add half an ulp, then floor).
// - Overflow saturates to the largest or smallest value and sets a sticky flag (saturation_occurred()),
//   which the controller reports; it is cleared only by clear_saturation().
// - Division by zero saturates toward the sign of the dividend (0 / 0 gives 0) and sets the flag.
// - Products use exact 128-bit intermediates built from 32x32->64 multiplies, quotients 64-bit divisions
//   (a few per quotient), so the type needs no __int128 (Cortex-M0/M3 builds).
#pragma once

#include <cstdint>
#include <limits>

#include "ntoa/compiler.hpp"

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
  const std::uint64_t ll = mul_u32(a_lo, b_lo), lh = mul_u32(a_lo, b_hi), hl = mul_u32(a_hi, b_lo), hh = mul_u32(a_hi, b_hi);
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
  // Shortcuts for operands below 1.0 in magnitude (sines, rotations, most lengths): their high word is 0.
  if ((ah | bh) == 0) return low >> 32;
  if (ah == 0) return (low >> 32) + mul_u32(al, bh);
  if (bh == 0) return (low >> 32) + mul_u32(ah, bl);
  const std::uint64_t mid = (low >> 32) + mul_u32(al, bh) + mul_u32(ah, bl);
  const std::uint64_t top = (mid >> 32) + mul_u32(ah, bh);
  return (top >> 32) != 0 ? ~std::uint64_t{0} : (top << 32) | (mid & 0xffffffffu);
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
constexpr bool div_scaled(std::uint64_t a, std::uint64_t d, int frac_bits, std::uint64_t& quotient, std::uint64_t& remainder) {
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

template <int FracBits = 32>
class Fixed {
  static_assert(FracBits > 0 && FracBits < 62, "FracBits must leave room for sign and integer bits");

 public:
  static constexpr int kFracBits = FracBits;
  static constexpr std::int64_t kOne = std::int64_t{1} << FracBits;
  static constexpr std::int64_t kMaxRaw = std::numeric_limits<std::int64_t>::max();
  static constexpr std::int64_t kMinRaw = -kMaxRaw;  // symmetric range: -min is always representable

  constexpr Fixed() = default;
  // From an integer (Eigen writes Scalar(0), Scalar(1), Scalar(2)).
  // cppcheck-suppress noExplicitConstructor ; implicit by design: Eigen's generic code writes Scalar(0) and 0
  constexpr Fixed(int v) : raw_(from_int(v)) {}  // NOLINT: implicit by design
  static constexpr Fixed from_raw(std::int64_t raw) { return Fixed(raw, RawTag{}); }
  // Rounded to nearest (ties toward +infinity), saturated; NaN gives 0 and raises the flag. constexpr:
  // literals convert at compile time. Integer-only (the IEEE-754 fields, shifted), so a fixed-point image
  // links no soft-float arithmetic for the conversions its configuration does at run time; those (values
  // not known to the compiler) share one out-of-line copy.
  NTOA_ALWAYS_INLINE static constexpr Fixed from_double(double v) {
    if (__builtin_is_constant_evaluated() || __builtin_constant_p(v)) return from_raw(raw_from_double(v));
    return from_raw(raw_from_double_at_run_time(v));
  }
  constexpr double to_double() const { return static_cast<double>(raw_) / static_cast<double>(kOne); }
  constexpr std::int64_t raw() const { return raw_; }

  static constexpr Fixed max() { return from_raw(kMaxRaw); }
  static constexpr Fixed lowest() { return from_raw(kMinRaw); }
  static constexpr Fixed epsilon() { return from_raw(1); }

  // Sticky saturation flag, shared by all values of this format (one control core per image).
  static bool saturation_occurred() { return flag(); }
  static void clear_saturation() { flag() = false; }
  // Returns v and raises the flag (outside constant evaluation): for results that had to be clamped.
  static constexpr Fixed report_saturation(Fixed v) {
    if (!__builtin_is_constant_evaluated()) flag() = true;
    return v;
  }

  friend constexpr Fixed operator+(Fixed a, Fixed b) {
    std::int64_t r = 0;
    if (__builtin_add_overflow(a.raw_, b.raw_, &r) || r < kMinRaw) return report_saturation(a.raw_ > 0 ? max() : lowest());
    return from_raw(r);
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return a + (-b); }
  friend constexpr Fixed operator-(Fixed a) { return from_raw(-a.raw_); }  // symmetric range: no overflow
  // Products and quotients go through out-of-line functions on the raw values: the 64-bit operands and
  // the result then travel in registers (AAPCS returns a Fixed through memory), and the code exists once.
  friend constexpr Fixed operator*(Fixed a, Fixed b) { return from_raw(mul_raw(a.raw_, b.raw_)); }
  friend constexpr Fixed operator/(Fixed a, Fixed b) { return from_raw(div_raw(a.raw_, b.raw_)); }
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

  static bool& flag() {
    static bool occurred = false;
    return occurred;
  }
  static constexpr std::int64_t from_int(int v) {
    constexpr std::int64_t limit = kMaxRaw >> FracBits;
    if (v > limit) return report_saturation(max()).raw_;
    if (v < -limit) return report_saturation(lowest()).raw_;
    return static_cast<std::int64_t>(v) * kOne;
  }

  NTOA_ALWAYS_INLINE static constexpr std::int64_t raw_from_double(double v) {
    const auto bits = __builtin_bit_cast(std::uint64_t, v);
    const bool negative = (bits >> 63) != 0;
    const int exponent = static_cast<int>((bits >> 52) & 0x7FFu);
    const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
    if (exponent == 0x7FF && fraction != 0) return report_saturation(Fixed::from_raw(0)).raw_;  // NaN has no fixed-point value
    if (exponent == 0x7FF) return saturated(negative);  // +-Inf
    // |v| = mantissa 2^(exponent - 1075), so |raw| = mantissa 2^shift before rounding.
    const std::uint64_t mantissa = exponent == 0 ? fraction : fraction | (std::uint64_t{1} << 52);
    const int shift = (exponent == 0 ? 1 : exponent) - 1075 + FracBits;
    if (shift >= 0) return shift > 10 ? saturated(negative) : with_sign(mantissa << shift, negative);  // 2^63 and up saturate
    if (shift < -54) return 0;  // below a quarter ulp
    const int drop = -shift;
    const std::uint64_t kept = mantissa >> drop;
    const std::uint64_t rest = mantissa & ((std::uint64_t{1} << drop) - 1), half = std::uint64_t{1} << (drop - 1);
    return with_sign(kept + ((negative ? rest > half : rest >= half) ? 1u : 0u), negative);
  }
  NTOA_NOINLINE static std::int64_t raw_from_double_at_run_time(double v) { return raw_from_double(v); }

  // round(a b / 2^FracBits), saturated.
  NTOA_NOINLINE static constexpr std::int64_t mul_raw(std::int64_t a, std::int64_t b) {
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

}  // namespace ntoa
