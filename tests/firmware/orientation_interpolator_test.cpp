// SPDX-License-Identifier: Apache-2.0
// The pose task's orientation between the planner's knots (task/orientation_interpolator.hpp), against the
// closed form of a steady rotation, q(t) = (cos(w t / 2), sin(w t / 2) n) q0 with omega = w n: knots at 100 Hz,
// read at 1 kHz, the rotation between the interpolated and the true orientation and the angular velocity
// error stay within the Hermite's error (T^4 / 384 of the curve's fourth derivative, (w / 2)^4: 2e-13 rad
// here) plus the scalar's rounding, in double and Q31.32; a knot given as -q (the same rotation) turns the
// same way. Past the newest knot the orientation brakes: omega_d falls from the knot's to zero within
// |omega| / alpha about the knot's axis, the angular acceleration within 5 % of alpha, and it comes to rest
// turned by 2 atan(|omega|^2 / (4 alpha)) (the closed form of the normalised quadratic), then holds.
#include <cmath>
#include <cstdio>

#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/task/orientation_interpolator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;
const V3 kAxis = V3(1.0, 2.0, 2.0) / 3.0;
constexpr double kRateRadps = 2.0;
constexpr double kAlphaRadps2 = 10.0;

// The rotation by w t about n (in the world) after a fixed one of 1 rad about x, whose axis is not n's:
// q(t) = (cos(w t / 2), sin(w t / 2) n) q0.
ntoa::UnitQuaternion<double> steady(double t) {
  const double h = 0.5 * kRateRadps * t;
  const double aw = std::cos(h);
  const V3 av = std::sin(h) * kAxis, bv(std::sin(0.5), 0.0, 0.0);
  const double bw = std::cos(0.5);
  const V3 v = aw * bv + bw * av + av.cross(bv);
  return {aw * bw - av.dot(bv), v(0), v(1), v(2)};
}

// The angle of the rotation between a and b.
double angle_between(const ntoa::UnitQuaternion<double>& a, const ntoa::UnitQuaternion<double>& b) {
  const double dot = std::abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
  const ntoa::UnitQuaternion<double> e = ntoa::times_conjugate(a, b);
  return 2.0 * std::atan2(e.vec().norm(), dot);
}

template <typename Scalar>
ntoa::UnitQuaternion<double> to_double(const ntoa::UnitQuaternion<Scalar>& q) {
  return {ntoa::ScalarTraits<Scalar>::to_double(q.w), ntoa::ScalarTraits<Scalar>::to_double(q.x),
          ntoa::ScalarTraits<Scalar>::to_double(q.y), ntoa::ScalarTraits<Scalar>::to_double(q.z)};
}

struct Errors {
  double angle_rad = 0, omega_radps = 0;
};

// Knots every 10 ms, each sent 30 ms ahead (as the simulated planner does), read at 1 kHz for 2 s;
// `flip` sends every other knot as -q.
template <typename Scalar>
Errors steady_rotation_errors(bool flip) {
  ntoa::OrientationInterpolator<Scalar, 4> interp(ntoa::ScalarTraits<Scalar>::from_double(kAlphaRadps2));
  interp.start(ntoa::quaternion_cast<Scalar>(steady(0.0)), 0);
  Errors worst;
  const std::uint64_t planner_us = 10000, lead_us = 30000;
  for (std::uint64_t now = 0; now <= 2000000; now += 1000) {
    if (now % planner_us == 0) {
      const double t = static_cast<double>(now + lead_us) * 1e-6;
      ntoa::UnitQuaternion<double> q = steady(t);
      if (flip && (now / planner_us) % 2 == 1) q = {-q.w, -q.x, -q.y, -q.z};
      interp.add({now + lead_us, ntoa::quaternion_cast<Scalar>(q), ntoa::scalar_cast<Scalar>(V3(kRateRadps * kAxis))},
                 now);
    }
    const auto r = interp.at(now);
    if (now < lead_us) continue;  // the first segment starts from rest at the start orientation
    const double t = static_cast<double>(now) * 1e-6;
    worst.angle_rad = std::max(worst.angle_rad, angle_between(to_double(r.q), steady(t)));
    const V3 omega = ntoa::scalar_cast<double>(r.angular_velocity_radps);
    worst.omega_radps = std::max(worst.omega_radps, (omega - kRateRadps * kAxis).norm());
  }
  return worst;
}

}  // namespace

TEST_GROUP(OrientationInterpolator){};

TEST(OrientationInterpolator, FollowsASteadyRotationWithinTheHermiteErrorAndRounding) {
  const Errors d = steady_rotation_errors<double>(false), q = steady_rotation_errors<ntoa::Q32>(false);
  const Errors flipped = steady_rotation_errors<double>(true);
  std::printf(
      "\n  steady rotation at 2 rad/s, knots at 100 Hz: double %.2e rad, %.2e rad/s; Q31.32 %.2e rad, %.2e rad/s; "
      "knots as -q %.2e rad",
      d.angle_rad, d.omega_radps, q.angle_rad, q.omega_radps, flipped.angle_rad);
  CHECK(d.angle_rad < 1e-12);
  CHECK(d.omega_radps < 1e-9);
  CHECK(q.angle_rad < 1e-8);
  CHECK(q.omega_radps < 1e-6);
  CHECK(flipped.angle_rad < 1e-12);
}

TEST(OrientationInterpolator, PastTheNewestKnotTheOrientationBrakesToRestWithinItsAccelerationLimit) {
  for (const double rate : {kRateRadps, 3.0}) {
    ntoa::OrientationInterpolator<double, 4> interp(kAlphaRadps2);
    interp.start(steady(0.0), 0);
    const V3 omega = rate * kAxis;
    interp.add({10000, steady(0.01), omega}, 0);
    const auto at_knot = interp.at(10000);
    CHECK(angle_between(at_knot.q, steady(0.01)) < 1e-15);
    CHECK((at_knot.angular_velocity_radps - omega).norm() < 1e-12);
    // Read every 0.1 ms from the knot until well past the stop.
    const double stop_s = rate / kAlphaRadps2;
    V3 previous = omega;
    double worst_acceleration = 0, worst_off_axis = 0, stopped_at_s = -1;
    for (std::uint64_t now = 10100; now <= 10000 + static_cast<std::uint64_t>(2e6 * stop_s); now += 100) {
      const auto r = interp.at(now);
      CHECK(std::abs(r.q.squared_norm() - 1.0) < 1e-14);
      worst_acceleration = std::max(worst_acceleration, (r.angular_velocity_radps - previous).norm() / 1e-4);
      worst_off_axis = std::max(worst_off_axis, r.angular_velocity_radps.cross(kAxis).norm());
      if (stopped_at_s < 0 && r.angular_velocity_radps.norm() == 0.0)
        stopped_at_s = static_cast<double>(now - 10000) * 1e-6;
      previous = r.angular_velocity_radps;
    }
    const auto rest = interp.at(10000 + 10000000);
    const double turned = angle_between(rest.q, steady(0.01)),
                 expected = 2.0 * std::atan(rate * rate / (4.0 * kAlphaRadps2));
    std::printf(
        "\n  braking from %.1f rad/s at %.0f rad/s^2: at rest after %.4f s (|omega| / alpha %.4f s), worst angular "
        "acceleration %.3f rad/s^2, "
        "turned %.6f rad (closed form %.6f, constant deceleration %.6f), off-axis %.1e rad/s",
        rate, kAlphaRadps2, stopped_at_s, stop_s, worst_acceleration, turned, expected, rate * stop_s / 2,
        worst_off_axis);
    CHECK(stopped_at_s >= stop_s - 1e-9 && stopped_at_s <= stop_s + 1e-4 + 1e-9);
    CHECK(worst_acceleration <= 1.05 * kAlphaRadps2);
    CHECK(worst_acceleration >= 0.95 * kAlphaRadps2);  // it brakes at the limit, not more gently
    CHECK(std::abs(turned - expected) < 1e-12);
    CHECK(worst_off_axis < 1e-12);
    CHECK(rest.angular_velocity_radps.norm() == 0.0);
  }
}
