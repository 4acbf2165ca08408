// SPDX-License-Identifier: Apache-2.0
// The Q31.32 scalar against exact 128-bit integer references (rounding, saturation and the sticky flag on
// random operands and on the edges), its math functions against long double, and the SVD and
// pseudoinverse in fixed point against double on PA10 Jacobians.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <random>

#include "ntoa/linalg/pseudoinverse.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using Q = ntoa::Q32;
__extension__ typedef __int128 i128;  // host-only exact reference
constexpr int F = Q::kFracBits;

static_assert(Q::from_double(0.5).raw() == (std::int64_t{1} << 31), "literals convert at compile time");
static_assert(Q::from_double(-1.0).raw() == -(std::int64_t{1} << 32), "negative literals");
static_assert(Q(3).raw() == 3 * Q::kOne, "integers");

std::int64_t saturate(i128 v) {
  if (v > Q::kMaxRaw) return Q::kMaxRaw;
  if (v < Q::kMinRaw) return Q::kMinRaw;
  return static_cast<std::int64_t>(v);
}

i128 floor_div(i128 n, i128 d) {  // d > 0
  i128 q = n / d;
  if ((n % d != 0) && (n < 0)) --q;
  return q;
}

// round(n / d) with ties toward +infinity, for d != 0.
i128 round_div(i128 n, i128 d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  return floor_div(2 * n + d, 2 * d);
}

std::vector<std::int64_t> operands(std::size_t random_count) {
  std::vector<std::int64_t> v = {0, 1, -1, 2, -2, Q::kOne, -Q::kOne, Q::kOne - 1, Q::kOne + 1, Q::kMaxRaw, Q::kMinRaw,
                                 Q::kMaxRaw - 1, Q::kMinRaw + 1, Q::kOne / 2, -Q::kOne / 2, std::int64_t{1} << 62,
                                 // the edges of the product's short paths: [-1, 1), and high words of -2^31
                                 -Q::kOne - 1, -Q::kOne + 1, Q::kOne / 2 + 1, -Q::kOne / 2 - 1, 3 * Q::kOne - 1,
                                 Q::kMinRaw + Q::kOne - 1, Q::kMinRaw + Q::kOne, Q::kMaxRaw - Q::kOne + 1};
  std::mt19937_64 rng(51);
  for (std::size_t i = 0; i < random_count; ++i) {
    const int bits = static_cast<int>(rng() % 63);  // magnitudes from 1 ulp to the whole range
    const auto magnitude = static_cast<std::int64_t>(rng() >> (64 - bits - 1) >> 1);
    v.push_back(rng() & 1 ? magnitude : -magnitude);
  }
  return v;
}

}  // namespace

TEST_GROUP(FixedPoint){void setup() override{Q::clear_saturation();
}
}
;

TEST(FixedPoint, AdditionSaturatesExactly) {
  const auto ops = operands(300);
  for (std::int64_t a : ops) {
    for (std::int64_t b : ops) {
      Q::clear_saturation();
      const i128 exact = static_cast<i128>(a) + b;
      const Q r = Q::from_raw(a) + Q::from_raw(b);
      LONGS_EQUAL(saturate(exact) == r.raw(), true);
      CHECK_EQUAL(exact > Q::kMaxRaw || exact < Q::kMinRaw, Q::saturation_occurred());
    }
  }
}

namespace {
// Every pair of operands through `op`, against the exact rounded result from `exact` (a 128-bit value
// before saturation); the flag must be raised exactly when the exact result is out of range.
template <typename Op, typename Exact>
void check_binary_against_exact(const char* name, Op op, Exact exact) {
  const auto ops = operands(300);
  for (std::int64_t a : ops) {
    for (std::int64_t b : ops) {
      Q::clear_saturation();
      i128 want = 0;
      if (!exact(a, b, want)) continue;  // case checked separately
      const Q r = op(Q::from_raw(a), Q::from_raw(b));
      if (saturate(want) != r.raw()) {
        std::printf("\n  %s %lld, %lld: got %lld want %lld", name, static_cast<long long>(a), static_cast<long long>(b),
                    static_cast<long long>(r.raw()), static_cast<long long>(saturate(want)));
        FAIL("result differs from the exact rounded result");
      }
      CHECK_EQUAL(want > Q::kMaxRaw || want < Q::kMinRaw, Q::saturation_occurred());
    }
  }
}
}  // namespace

TEST(FixedPoint, MultiplicationRoundsToNearestTiesUp) {
  check_binary_against_exact(
      "mul", [](Q x, Q y) { return x * y; },
      [](std::int64_t a, std::int64_t b, i128& want) {
        want = floor_div(static_cast<i128>(a) * b + (static_cast<i128>(1) << (F - 1)), static_cast<i128>(1) << F);
        return true;
      });
}

TEST(FixedPoint, DivisionRoundsToNearestAndSaturates) {
  check_binary_against_exact(
      "div", [](Q x, Q y) { return x / y; },
      [](std::int64_t a, std::int64_t b, i128& want) {
        if (b == 0) return false;
        want = round_div(static_cast<i128>(a) * (static_cast<i128>(1) << F), b);
        return true;
      });
  for (std::int64_t a : {std::int64_t{0}, Q::kOne, -Q::kOne}) {
    Q::clear_saturation();
    CHECK_EQUAL(a == 0 ? 0 : (a > 0 ? Q::kMaxRaw : Q::kMinRaw), (Q::from_raw(a) / Q(0)).raw());
    CHECK_TRUE(Q::saturation_occurred());
  }
}

TEST(FixedPoint, FromDoubleIsTheRoundedScaledValue) {
  // Reference in long double (64-bit mantissa on the host: v 2^F + 1/2 is exact in this range).
  std::mt19937_64 rng(3);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.5,
                                -0.5,
                                1e-300,
                                -1e-300,
                                2.3283064365386963e-10,
                                -2.3283064365386963e-10,
                                1.1641532182693481e-10,
                                -1.1641532182693481e-10,
                                2147483647.9999999,
                                -2147483648.0,
                                2147483648.0,
                                1e300};
  for (int i = 0; i < 200000; ++i) {
    const double mantissa = static_cast<double>(rng() >> 11) / 9007199254740992.0;  // [0, 1), 53 bits
    values.push_back(std::ldexp(rng() & 1 ? mantissa : -mantissa, static_cast<int>(rng() % 100) - 66));
  }
  for (double v : values) {
    Q::clear_saturation();
    const long double rounded = std::floor(static_cast<long double>(v) * 4294967296.0L + 0.5L);
    const bool out_of_range =
        rounded > static_cast<long double>(Q::kMaxRaw) || rounded < static_cast<long double>(Q::kMinRaw);
    const std::int64_t want = out_of_range ? (v > 0 ? Q::kMaxRaw : Q::kMinRaw) : static_cast<std::int64_t>(rounded);
    const Q got = Q::from_double(v);
    if (got.raw() != want) {
      std::printf("\n  from_double(%.17g) = %lld, want %lld", v, static_cast<long long>(got.raw()),
                  static_cast<long long>(want));
      FAIL("from_double is not the rounded scaled value");
    }
    CHECK_EQUAL(out_of_range, Q::saturation_occurred());
  }
  Q::clear_saturation();
  CHECK_EQUAL(0, Q::from_double(std::nan("")).raw());
  CHECK_TRUE(Q::saturation_occurred());
  CHECK_EQUAL(Q::kMinRaw, Q::from_double(-HUGE_VAL).raw());
  CHECK_EQUAL(Q::kMaxRaw, Q::from_double(HUGE_VAL).raw());
}

TEST(FixedPoint, SqrtSeedIsWithinOneOverItsWholeRange) {
  for (std::uint64_t t = std::uint64_t{1} << 30; t < (std::uint64_t{1} << 32); t += 977) {
    const auto y = static_cast<std::int64_t>(ntoa::fixed_detail::isqrt_u32_approx(static_cast<std::uint32_t>(t)));
    const auto exact = static_cast<std::int64_t>(std::sqrt(static_cast<long double>(t)));
    if (y - exact > 1 || exact - y > 1) {
      std::printf("\n  seed of %llu: %lld, exact %lld", static_cast<unsigned long long>(t), static_cast<long long>(y),
                  static_cast<long long>(exact));
      FAIL("the 32-bit root estimate is off by more than one");
    }
  }
}

TEST(FixedPoint, SqrtIsTheRoundedExactRoot) {
  auto ops = operands(20000);
  // Where rounding and the final correction decide: raw values whose scaled value n = raw 2^32 sits at,
  // just below and just above a perfect square or a square of a half-integer root.
  std::mt19937_64 rng(7);
  for (int i = 0; i < 4000; ++i) {
    const int bits = 16 + static_cast<int>(rng() % 32);
    const i128 root = static_cast<i128>(rng() >> (64 - bits));
    for (const i128 n : {root * root, root * root + root, root * root + root + 1}) {
      const i128 raw = n >> F;
      for (const i128 r : {raw - 1, raw, raw + 1}) {
        if (r >= 0 && r <= Q::kMaxRaw) ops.push_back(static_cast<std::int64_t>(r));
      }
    }
  }
  for (std::int64_t a : ops) {
    if (a < 0) continue;
    const Q r = ntoa::sqrt(Q::from_raw(a));
    // raw(r) must be the integer nearest to sqrt(a 2^F): (r - 1/2)^2 <= a 2^F < (r + 1/2)^2.
    const i128 n4 = (static_cast<i128>(a) << F) * 4;
    const i128 lo = r.raw() == 0 ? 0 : 2 * static_cast<i128>(r.raw()) - 1, hi = 2 * static_cast<i128>(r.raw()) + 1;
    if (!(lo * lo <= n4 && n4 < hi * hi)) {
      std::printf("\n  sqrt raw %lld -> %lld", static_cast<long long>(a), static_cast<long long>(r.raw()));
      FAIL("sqrt is not the rounded root");
    }
  }
  Q::clear_saturation();
  CHECK_EQUAL(0, ntoa::sqrt(Q::from_double(-1.0)).raw());
  CHECK_TRUE(Q::saturation_occurred());
}

TEST(FixedPoint, SinCosWithinTheirDocumentedError) {
  // Joint angles over the full PA10 range (+-255 deg) and beyond: [-3 pi, 3 pi].
  double worst = 0;
  for (int i = -300000; i <= 300000; ++i) {
    const long double x = 3.0L * 3.14159265358979323846L * i / 300000.0L;
    const Q qx = Q::from_double(static_cast<double>(x));
    const long double xq = static_cast<long double>(qx.raw()) / Q::kOne;  // the value actually represented
    worst = std::max(
        worst, static_cast<double>(std::fabs(static_cast<long double>(ntoa::sin(qx).to_double()) - std::sin(xq))));
    worst = std::max(
        worst, static_cast<double>(std::fabs(static_cast<long double>(ntoa::cos(qx).to_double()) - std::cos(xq))));
    Q s(0), c(0);
    ntoa::sin_cos(qx, s, c);  // one reduction for both: the same values, bit for bit
    CHECK_TRUE(s == ntoa::sin(qx) && c == ntoa::cos(qx));
  }
  std::printf("\n  sin/cos on [-3 pi, 3 pi]: worst error %.2e (%.1f ulp)", worst, worst * Q::kOne);
  CHECK(worst <= 4.0 / Q::kOne);  // 4 ulp = 9.3e-10
  CHECK_FALSE(Q::saturation_occurred());
}

TEST(FixedPoint, MathThroughTheTraits) {
  DOUBLES_EQUAL(1.41421356237, ntoa::math::sqrt(Q(2)).to_double(), 1e-9);
  DOUBLES_EQUAL(0.5, ntoa::math::sin(ntoa::lit<Q>(0.52359877559829887)).to_double(), 1e-9);
  DOUBLES_EQUAL(2.5, ntoa::math::abs(ntoa::lit<Q>(-2.5)).to_double(), 0.0);
  CHECK_TRUE(ntoa::math::epsilon<Q>().raw() == 1);
}

// The same JacobiSvd template in Q31.32 on PA10 Jacobians along random configurations: sweeps within the
// cap and J^+ close to the double result on well-conditioned matrices.
TEST(FixedPoint, SvdAndPseudoinverseMatchDoubleOnPa10Jacobians) {
  const auto model = ntoa::pa10_model<double>();
  ntoa::test::Random rng(52);
  ntoa::JacobiSvd<double, 3, 7> svd_d;
  ntoa::JacobiSvd<Q, 3, 7> svd_q;
  double worst_relative = 0;
  int worst_sweeps = 0, tested = 0;
  for (int n = 0; n < 2000; ++n) {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, rng.joints_within(model), pose);
    const ntoa::Matrix<double, 3, 7> j = ntoa::end_effector_jacobian(pose);
    svd_d.compute(j);
    if (svd_d.singular_values()(2) < 0.05 * svd_d.singular_values()(0)) continue;  // well-conditioned only
    const ntoa::Matrix<Q, 3, 7> jq = ntoa::scalar_cast<Q>(j);
    CHECK_TRUE(svd_q.compute(jq) != ntoa::SvdStatus::invalid_input);
    worst_sweeps = std::max(worst_sweeps, svd_q.sweeps());
    CHECK_TRUE(svd_q.status() == ntoa::SvdStatus::converged);
    const ntoa::Matrix<double, 7, 3> pd = ntoa::pseudoinverse(svd_d);
    const ntoa::Matrix<Q, 7, 3> pq = ntoa::pseudoinverse(svd_q);
    const ntoa::Matrix<double, 7, 3> diff = ntoa::scalar_cast<double>(pq) - pd;
    worst_relative = std::max(worst_relative, diff.norm() / pd.norm());
    ++tested;
  }
  std::printf(
      "\n  Q31.32 SVD on %d PA10 Jacobians (sigma_min / sigma_max >= 0.05): worst sweeps %d, worst |J+ - J+_double| / "
      "|J+| = %.2e",
      tested, worst_sweeps, worst_relative);
  CHECK(tested > 500);
  CHECK(worst_relative < 1e-6);
  CHECK_FALSE(Q::saturation_occurred());
}

// The warm-started update() along a moving arm (1 mrad per step, like a 1 kHz loop, with a jump every
// 1000 steps): every factorisation converges, agrees with a factorisation from scratch in double, and the
// carried left vectors do not lose orthogonality however long the run (the bug a warm start invites).
template <typename Scalar>
double orthogonality_error(const ntoa::Matrix<Scalar, 3, 3>& u_scalar) {
  const ntoa::Matrix<double, 3, 3> u = ntoa::scalar_cast<double>(u_scalar);
  return (u.transpose() * u - ntoa::Matrix<double, 3, 3>::Identity()).cwiseAbs().maxCoeff();
}

template <typename Scalar>
void check_warm_started_svd_along_a_path(int steps, double pinv_tolerance) {
  const auto model = ntoa::pa10_model<double>();
  ntoa::test::Random rng(53);
  ntoa::JacobiSvd<double, 3, 7> reference;
  ntoa::JacobiSvd<Scalar, 3, 7> warm, cold;
  ntoa::Vector<double, 7> q = rng.joints_within(model), direction = rng.uniform_matrix<7, 1>().normalized();
  double worst_pinv = 0, worst_orthogonality = 0, worst_cold_orthogonality = 0;
  int worst_sweeps = 0, warm_sweeps = 0, cold_sweeps = 0;
  for (int n = 0; n < steps; ++n) {
    if (n % 1000 == 999) q = rng.joints_within(model);
    if (n % 100 == 0) direction = rng.uniform_matrix<7, 1>().normalized();
    q += 1e-3 * direction;
    for (int i = 0; i < 7; ++i) {
      if (q(i) < model.joint_min_rad(i) || q(i) > model.joint_max_rad(i)) direction(i) = -direction(i);
    }
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, q, pose);
    const ntoa::Matrix<double, 3, 7> j = ntoa::end_effector_jacobian(pose);
    const ntoa::Matrix<Scalar, 3, 7> js = ntoa::scalar_cast<Scalar>(j);
    CHECK_TRUE(warm.update(js) == ntoa::SvdStatus::converged);
    cold.compute(js);
    worst_sweeps = std::max(worst_sweeps, warm.sweeps());
    warm_sweeps += warm.sweeps();
    cold_sweeps += cold.sweeps();
    worst_orthogonality = std::max(worst_orthogonality, orthogonality_error(warm.left_vectors()));
    worst_cold_orthogonality = std::max(worst_cold_orthogonality, orthogonality_error(cold.left_vectors()));
    reference.compute(j);
    if (reference.singular_values()(2) < 0.05 * reference.singular_values()(0)) continue;  // conditioned only
    const ntoa::Matrix<double, 7, 3> pd = ntoa::pseudoinverse(reference);
    worst_pinv = std::max(worst_pinv, (ntoa::scalar_cast<double>(ntoa::pseudoinverse(warm)) - pd).norm() / pd.norm());
  }
  std::printf(
      "\n  warm-started SVD, %d steps: worst |U^T U - I| %.1e (from scratch %.1e), worst |J+ - J+_double| / |J+| %.1e, "
      "sweeps worst %d, "
      "mean %.2f (from scratch %.2f)",
      steps, worst_orthogonality, worst_cold_orthogonality, worst_pinv, worst_sweeps, double(warm_sweeps) / steps,
      double(cold_sweeps) / steps);
  // As orthogonal as a factorisation from scratch (within a factor of two), at any length of run.
  CHECK(worst_orthogonality <= 2 * worst_cold_orthogonality + 4 * ntoa::to_double(ntoa::math::epsilon<Scalar>()));
  CHECK(worst_pinv < pinv_tolerance);
  // restart() forgets the carried vectors: the next update is a factorisation from scratch, bit for bit.
  warm.restart();
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(model, q, pose);
  const ntoa::Matrix<Scalar, 3, 7> js = ntoa::scalar_cast<Scalar>(ntoa::end_effector_jacobian(pose));
  warm.update(js);
  cold.compute(js);
  CHECK_TRUE(warm.left_vectors() == cold.left_vectors() && warm.row_basis() == cold.row_basis() &&
             warm.singular_values() == cold.singular_values());
}

TEST(FixedPoint, WarmStartedSvdStaysOrthogonalAlongALongPath) {
  check_warm_started_svd_along_a_path<double>(200000, 1e-12);
  check_warm_started_svd_along_a_path<float>(50000, 1e-4);
  check_warm_started_svd_along_a_path<Q>(50000, 1e-6);
  CHECK_FALSE(Q::saturation_occurred());
}

namespace {
// Every operation and math function on every (pair of) edge value(s) (INT64_MIN included) terminates
// with a value in the symmetric range: under UBSan (the sanitize suite) any undefined step fails the run.
void check_in_range(Q v) {
  CHECK(v.raw() >= Q::kMinRaw);
  CHECK(v.raw() <= Q::kMaxRaw);
}
}  // namespace

TEST(FixedPoint, TheMostNegativeRawValueIsClampedAndEveryOperationOnItIsDefined) {
  const std::int64_t int64_min = std::numeric_limits<std::int64_t>::min();
  Q::clear_saturation();
  const Q clamped = Q::from_raw(int64_min);
  CHECK_EQUAL(Q::kMinRaw, clamped.raw());
  CHECK_TRUE(Q::saturation_occurred());
  std::vector<std::int64_t> edges = operands(0);
  edges.push_back(int64_min);
  edges.push_back(int64_min + 2);
  for (std::int64_t a : edges) {
    const Q x = Q::from_raw(a);
    check_in_range(-x);
    CHECK_EQUAL(x.raw(), (-(-x)).raw());
    check_in_range(ntoa::abs(x));
    check_in_range(ntoa::sqrt(ntoa::abs(x)));
    check_in_range(ntoa::sqrt(x));  // negative: 0 and the flag
    check_in_range(ntoa::sin(x));
    check_in_range(ntoa::cos(x));
    Q s, c;
    ntoa::sin_cos(x, s, c);
    check_in_range(s);
    check_in_range(c);
    const std::int64_t whole = ntoa::ScalarTraits<Q>::round_to_int(x);
    CHECK(whole >= -(std::int64_t{1} << 31) && whole <= (std::int64_t{1} << 31));
    for (std::int64_t b : edges) {
      const Q y = Q::from_raw(b);
      check_in_range(x + y);
      check_in_range(x - y);
      check_in_range(x * y);
      check_in_range(x / y);  // INT64_MIN as divisor once hung: the shift room of the divisor was 0
    }
  }
  CHECK_EQUAL(-2, (Q(1) / clamped).raw());  // round(2^64 / -(2^63 - 1)): the divisor 2^63 no longer occurs
}

// Wire fractions: from_binary_fraction and to_binary_fraction saturate instead of overflowing, round like
// round_to_int for every bit count, and refuse bit counts the wire cannot have.
TEST(FixedPoint, BinaryFractionsSaturateAndRoundForEveryBitCount) {
  using Traits = ntoa::ScalarTraits<Q>;
  for (int bits = 0; bits <= 62; ++bits) {
    for (std::int64_t raw : operands(50)) {
      Q::clear_saturation();
      const i128 exact = round_div(static_cast<i128>(raw) * (static_cast<i128>(1) << F), static_cast<i128>(1) << bits);
      const Q got = Traits::from_binary_fraction(raw, bits);
      CHECK_EQUAL(saturate(exact), got.raw());
      CHECK_EQUAL(exact > Q::kMaxRaw || exact < Q::kMinRaw, Q::saturation_occurred());
      Q::clear_saturation();
      const i128 back = round_div(static_cast<i128>(raw) * (static_cast<i128>(1) << bits), static_cast<i128>(1) << F);
      CHECK_EQUAL(saturate(back), Traits::to_binary_fraction(Q::from_raw(raw), bits));
      CHECK_EQUAL(back > Q::kMaxRaw || back < Q::kMinRaw, Q::saturation_occurred());
    }
  }
  Q::clear_saturation();
  CHECK_EQUAL(0, Traits::from_binary_fraction(1, 63).raw());
  CHECK_TRUE(Q::saturation_occurred());
  Q::clear_saturation();
  CHECK_EQUAL(0, Traits::to_binary_fraction(Q(1), -1));
  CHECK_TRUE(Q::saturation_occurred());
}
