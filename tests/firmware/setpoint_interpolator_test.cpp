// SPDX-License-Identifier: Apache-2.0
// The planner's setpoints to the control rate (task/setpoint_interpolator.hpp): a cubic sampled at the
// knots comes back exactly (Hermite reproduces cubics); the paper's circle sent at 100 Hz comes back within
// the Hermite error bound h^4 / 384 max |r''''| at 1 kHz, in double, float and Q31.32; every reason for a
// rejection is counted and leaves the reference as it was; accepted segments keep the speed and
// acceleration limits; a silent planner's reference brakes to rest at the acceleration limit, and the next
// setpoint continues from where it stopped.
#include <cmath>
#include <cstdio>
#include <random>

#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/task/circle_path.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "ntoa/task/setpoint_interpolator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;

template <typename Scalar>
ntoa::SetpointLimits<Scalar> limits(double speed = 0.5, double accel = 5.0) {
  return {ntoa::lit<Scalar>(speed),
          ntoa::lit<Scalar>(accel),
          ntoa::scalar_cast<Scalar>(V3(-1.5, -1.5, 0.0)),
          ntoa::scalar_cast<Scalar>(V3(1.5, 1.5, 2.0)),
          20000,
          1000};
}

template <typename Scalar>
ntoa::Setpoint<Scalar> setpoint(std::uint32_t sequence, std::uint64_t t_us, const V3& p, const V3& v) {
  return {sequence, t_us, ntoa::scalar_cast<Scalar>(p), ntoa::scalar_cast<Scalar>(v)};
}

// The circle at `planner_hz`, each setpoint sent one planner period ahead of its time; the worst distance
// from the interpolated reference to the circle at 1 kHz.
template <typename Scalar>
double circle_error(double planner_hz) {
  const ntoa::CirclePath path = ntoa::paper_circle();
  ntoa::SetpointInterpolator<Scalar> interp(limits<Scalar>());
  interp.start(ntoa::scalar_cast<Scalar>(path.position_m(0.0)), 0);
  const auto period_us = static_cast<std::uint64_t>(std::llround(1e6 / planner_hz));
  std::uint32_t sequence = 0;
  std::uint64_t next_us = period_us;
  double worst = 0;
  for (std::uint64_t now_us = 0; now_us <= 10000000u; now_us += 1000) {
    while (next_us <= now_us + period_us && next_us <= 10000000u) {
      const double t = 1e-6 * static_cast<double>(next_us);
      CHECK_TRUE(interp.offer(setpoint<Scalar>(++sequence, next_us, path.position_m(t), path.velocity_mps(t)), now_us));
      next_us += period_us;
    }
    const auto r = interp.at(now_us);
    const V3 truth = path.position_m(1e-6 * static_cast<double>(now_us));
    worst = std::max(worst, (ntoa::scalar_cast<double>(r.position_m) - truth).norm());
  }
  return worst;
}

// max |r''''| of the circle over its duration, by fourth central differences of its closed form.
double circle_fourth_derivative_max() {
  const ntoa::CirclePath path = ntoa::paper_circle();
  const double h = 1e-3;
  double worst = 0;
  for (double t = 2 * h; t <= path.duration_s - 2 * h; t += 0.01) {
    const V3 d4 = (path.position_m(t + 2 * h) - 4 * path.position_m(t + h) + 6 * path.position_m(t) -
                   4 * path.position_m(t - h) + path.position_m(t - 2 * h)) /
                  (h * h * h * h);
    worst = std::max(worst, d4.norm());
  }
  return worst;
}

}  // namespace

TEST_GROUP(SetpointInterpolator){};

TEST(SetpointInterpolator, ACubicSampledAtTheKnotsComesBackExactly) {
  const V3 c0(0.1, -0.2, 1.0), c1(0.05, 0.02, -0.03), c2(-0.04, 0.03, 0.02), c3(0.02, -0.01, 0.015);
  const auto p = [&](double t) -> V3 { return c0 + t * c1 + t * t * c2 + t * t * t * c3; };
  const auto v = [&](double t) -> V3 { return c1 + 2 * t * c2 + 3 * t * t * c3; };
  ntoa::SetpointInterpolator<double> interp(limits<double>(10, 100));
  interp.start(p(0), 0);
  CHECK_TRUE(interp.offer(setpoint<double>(1, 10000, p(0.01), v(0.01)), 0));  // from rest: a segment of its own
  double worst_p = 0, worst_v = 0;
  std::uint32_t sequence = 1;
  for (std::uint64_t now_us = 10000; now_us <= 2000000; now_us += 1000) {
    if (now_us % 10000 == 0)
      CHECK_TRUE(interp.offer(setpoint<double>(++sequence, now_us + 10000, p(1e-6 * double(now_us + 10000)),
                                               v(1e-6 * double(now_us + 10000))),
                              now_us));
    const auto r = interp.at(now_us);
    const double t = 1e-6 * static_cast<double>(now_us);
    worst_p = std::max(worst_p, (r.position_m - p(t)).norm());
    worst_v = std::max(worst_v, (r.velocity_mps - v(t)).norm());
  }
  std::printf("\n  a cubic through 100 Hz knots, at 1 kHz: max |r - p| %.1e m, |r' - p'| %.1e m/s", worst_p, worst_v);
  CHECK(worst_p < 1e-14);
  CHECK(worst_v < 1e-12);
}

TEST(SetpointInterpolator, ThePapersCircleAt100HzIsWithinTheHermiteBound) {
  const double h = 0.01, bound = h * h * h * h / 384 * circle_fourth_derivative_max();
  const double e_double = circle_error<double>(100), e_float = circle_error<float>(100),
               e_q = circle_error<ntoa::Q32>(100);
  const double e_50 = circle_error<double>(50);
  std::printf(
      "\n  circle from 100 Hz setpoints at 1 kHz: max error %.2e m (double), %.2e (float), %.2e (Q31.32); bound %.2e "
      "m; "
      "from 50 Hz %.2e m",
      e_double, e_float, e_q, bound, e_50);
  // The bound's max |r''''| is sampled every 10 ms: 5 % is left for what the samples miss (the error comes
  // within 0.2 % of the bound: a Hermite segment's error is h^4 / 384 r'''' at its middle).
  const double sampled = 1.05 * bound;
  CHECK(e_double <= sampled);
  CHECK(e_double > 0.5 * bound);     // the bound is nearly attained: the check is sharp
  CHECK(e_q <= sampled + 1e-8);      // Q31.32's rounding of the coefficients, 2^-32 m each
  CHECK(e_float <= sampled + 1e-6);  // float's 24 bits at 1 m
  CHECK(e_50 <= 16 * sampled);       // h^4: twice the period, 16 times the bound
}

TEST(SetpointInterpolator, EveryRejectionIsCountedAndChangesNothing) {
  using R = ntoa::SetpointReject;
  ntoa::SetpointInterpolator<double> interp(limits<double>(0.5, 500.0));
  const V3 p0(0.2, 0.1, 1.0);
  CHECK_FALSE(interp.offer(setpoint<double>(1, 10000, p0, V3::Zero()), 0));  // before start()
  LONGS_EQUAL(1, interp.rejected(R::not_started));
  CHECK_TRUE(interp.start(p0, 0));
  CHECK_TRUE(interp.offer(setpoint<double>(7, 10000, p0 + V3(0.001, 0, 0), V3(0.1, 0, 0)), 0));
  const auto before = interp.reference(5000);
  const double nan = std::nan("");
  struct Case {
    R reason;
    ntoa::Setpoint<double> s;
  };
  const Case cases[] = {
      {R::not_finite, setpoint<double>(8, 20000, V3(nan, 0, 1), V3::Zero())},
      {R::out_of_sequence, setpoint<double>(7, 20000, p0, V3::Zero())},
      {R::late, setpoint<double>(8, 10000, p0, V3::Zero())},
      {R::too_soon, setpoint<double>(8, 10000 + 999, p0 + V3(0.001, 0, 0), V3(0.1, 0, 0))},
      {R::too_far_ahead, setpoint<double>(8, 10000 + 20001, p0, V3::Zero())},
      {R::out_of_workspace, setpoint<double>(8, 20000, V3(0.2, 0.1, 2.5), V3::Zero())},
      {R::too_abrupt, setpoint<double>(8, 20000, p0 + V3(0.05, 0, 0), V3(0.1, 0, 0))},  // 5 cm in 10 ms
      {R::too_fast, setpoint<double>(8, 20000, p0 + V3(0.007, 0, 0), V3(0.6, 0, 0))},   // smooth, but 0.6 m/s
  };
  for (const Case& c : cases) {
    const std::uint32_t was = interp.rejected(c.reason);
    CHECK_FALSE(interp.offer(c.s, 5000));
    LONGS_EQUAL(was + 1, interp.rejected(c.reason));
    const auto after = interp.reference(5000);
    CHECK_TRUE(after.position_m == before.position_m && after.velocity_mps == before.velocity_mps);
  }
  // A gap in the sequence is fine, and so is a segment of exactly max_interval_us; then the four knots are
  // full while the second is still ahead of now.
  CHECK_TRUE(interp.offer(setpoint<double>(9, 20000, p0 + V3(0.002, 0, 0), V3(0.1, 0, 0)), 5000));
  CHECK_TRUE(interp.offer(setpoint<double>(10, 40000, p0 + V3(0.004, 0, 0), V3(0.1, 0, 0)), 5000));
  CHECK_FALSE(interp.offer(setpoint<double>(11, 50000, p0 + V3(0.005, 0, 0), V3(0.1, 0, 0)), 5000));
  for (int r = 0; r < static_cast<int>(R::count); ++r) LONGS_EQUAL(1, interp.rejected(static_cast<R>(r)));
  CHECK_TRUE(
      interp.offer(setpoint<double>(11, 50000, p0 + V3(0.005, 0, 0), V3(0.1, 0, 0)), 10000));  // once the first is past
}

TEST(SetpointInterpolator, TheWorkspaceHoldsWhereBrakingWouldStopAndBadLimitsRefuseToStart) {
  ntoa::SetpointInterpolator<double> interp(limits<double>(0.5, 5.0));
  CHECK_TRUE(interp.start(V3(1.48, 0.1, 1.0), 0));
  // At 1.49 m moving +x at 0.5 m/s, braking at 5 m/s^2 stops 25 mm further: beyond the box's 1.5 m.
  CHECK_FALSE(interp.offer(setpoint<double>(1, 20000, V3(1.49, 0.1, 1.0), V3(0.5, 0, 0)), 0));
  LONGS_EQUAL(1, interp.rejected(ntoa::SetpointReject::out_of_workspace));
  CHECK_TRUE(interp.offer(setpoint<double>(1, 20000, V3(1.4805, 0.1, 1.0), V3(0.05, 0, 0)), 0));  // stops at 1.48075 m
  // A sequence number that wraps is newer.
  ntoa::SetpointInterpolator<double> wrapping(limits<double>(0.5, 5.0));
  CHECK_TRUE(wrapping.start(V3(0.2, 0.1, 1.0), 0));
  CHECK_TRUE(wrapping.offer(setpoint<double>(0xFFFFFFFFu, 10000, V3(0.2, 0.1, 1.0), V3::Zero()), 0));
  CHECK_TRUE(wrapping.offer(setpoint<double>(0, 20000, V3(0.2, 0.1, 1.0), V3::Zero()), 0));
  CHECK_FALSE(wrapping.offer(setpoint<double>(0xFFFFFFFFu, 30000, V3(0.2, 0.1, 1.0), V3::Zero()), 0));
  // Limits that are not valid: start() refuses, every setpoint is not_started.
  ntoa::SetpointLimits<double> bad[4] = {limits<double>(0.5, 0.0), limits<double>(0.5, 5.0), limits<double>(0.5, 5.0),
                                         limits<double>(std::nan(""), 5.0)};
  bad[1].workspace_min_m(2) = 3.0;    // min above max
  bad[2].max_interval_us = 10000001;  // beyond 10 s
  for (const auto& l : bad) {
    ntoa::SetpointInterpolator<double> refused(l);
    CHECK_FALSE(refused.start(V3(0.2, 0.1, 1.0), 0));
    CHECK_FALSE(refused.offer(setpoint<double>(1, 10000, V3(0.2, 0.1, 1.0), V3::Zero()), 0));
    LONGS_EQUAL(1, refused.rejected(ntoa::SetpointReject::not_started));
  }
}

TEST(SetpointInterpolator, AcceptedSegmentsKeepTheSpeedAndAccelerationLimits) {
  const double speed = 0.5, accel = 5.0;
  ntoa::SetpointInterpolator<double> interp(limits<double>(speed, accel));
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  V3 p(0.2, 0.1, 1.0), v = V3::Zero();
  interp.start(p, 0);
  int accepted = 0, offered = 0;
  double worst_speed = 0, worst_accel = 0;
  V3 last_velocity = V3::Zero();
  std::uint32_t sequence = 0;
  std::uint64_t newest_us = 0;
  for (std::uint64_t now_us = 0; now_us < 5000000; now_us += 1000) {
    if (now_us % 10000 == 0) {
      if (newest_us < now_us) {  // the last was refused: the reference brakes from the newest knot
        const auto here = interp.reference(now_us);
        p = here.position_m;
        v = here.velocity_mps;
      }
      const double t = 1e-6 * static_cast<double>(now_us + 10000 - std::max(newest_us, now_us));
      const V3 v_next = v + 0.025 * V3(jitter(rng), jitter(rng), jitter(rng));  // a random walk up to the limits
      const V3 p_next = p + 0.5 * t * (v + v_next) + 2e-5 * V3(jitter(rng), jitter(rng), jitter(rng));
      ++offered;
      if (interp.offer(setpoint<double>(++sequence, now_us + 10000, p_next, v_next), now_us)) {
        ++accepted;
        p = p_next;
        v = v_next;
        newest_us = now_us + 10000;
      }
    }
    const auto r = interp.at(now_us);
    worst_speed = std::max(worst_speed, r.velocity_mps.norm());
    if (now_us > 0) worst_accel = std::max(worst_accel, (r.velocity_mps - last_velocity).norm() / 1e-3);
    last_velocity = r.velocity_mps;
  }
  std::printf(
      "\n  random setpoints: %d of %d accepted; reference max speed %.3f m/s (limit %.1f), max acceleration %.3f m/s^2 "
      "(limit %.1f)",
      accepted, offered, worst_speed, speed, worst_accel, accel);
  CHECK(accepted > offered / 4);
  CHECK(accepted < offered);  // some were refused: the walk reached the limits
  CHECK(worst_speed <= speed * (1 + 1e-9));
  CHECK(worst_accel <= accel * (1 + 1e-6));
}

TEST(SetpointInterpolator, ASilentPlannersReferenceBrakesToRestAndTheNextSetpointContinuesFromThere) {
  const double accel = 2.0;
  ntoa::SetpointLimits<double> slow = limits<double>(0.5, accel);
  slow.max_interval_us = 100000;  // 10 Hz knots
  ntoa::SetpointInterpolator<double> interp(slow);
  const V3 p0(0.2, 0.1, 1.0), v(0.2, -0.1, 0.05);
  interp.start(p0, 0);
  // From rest to v at v / 0.2 s (1.15 m/s^2), then cruising at v; knots every 0.1 s, the last at 0.5 s.
  std::uint32_t sequence = 0;
  const auto along = [&](double t) -> V3 {
    return t <= 0.2 ? V3(p0 + 0.5 * (t * t / 0.2) * v) : V3(p0 + 0.1 * v + (t - 0.2) * v);
  };
  for (std::uint64_t t_us = 100000; t_us <= 500000; t_us += 100000) {
    const double t = 1e-6 * static_cast<double>(t_us);
    CHECK_TRUE(interp.offer(setpoint<double>(++sequence, t_us, along(t), std::min(t / 0.2, 1.0) * v), t_us - 100000));
  }
  const double speed = v.norm(), stop_s = speed / accel;
  const auto at_last = interp.reference(500000);
  CHECK_FALSE(interp.past_newest(500000));
  CHECK_TRUE(interp.past_newest(500001));
  double worst_gap = 0;
  for (std::uint64_t now_us = 500000; now_us <= 1000000; now_us += 1000) {
    const double tau = std::min(1e-6 * static_cast<double>(now_us - 500000), stop_s);
    const auto r = interp.at(now_us);
    const V3 expected = at_last.position_m + (speed * tau - 0.5 * accel * tau * tau) * v / speed;  // closed form
    worst_gap = std::max(worst_gap, (r.position_m - expected).norm());
    DOUBLES_EQUAL(speed - accel * tau, r.velocity_mps.norm(), 1e-12);
  }
  CHECK(worst_gap < 1e-12);
  const auto held = interp.at(1000000);
  CHECK_TRUE(held.velocity_mps.isZero());
  // The planner speaks again at 1 s: the new segment starts at the held point, at rest.
  CHECK_TRUE(
      interp.offer(setpoint<double>(++sequence, 1010000, held.position_m + V3(1e-5, 0, 0), V3(0.002, 0, 0)), 1000000));
  const auto resumed = interp.at(1000000);
  CHECK((resumed.position_m - held.position_m).norm() < 1e-15);
  CHECK(resumed.velocity_mps.norm() < 1e-15);
}
