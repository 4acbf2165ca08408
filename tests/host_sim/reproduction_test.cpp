// SPDX-License-Identifier: Apache-2.0
// What the reproduction must show, asserted on the built-in scenes through the simulator library:
// MVN collides, the avoidance schemes keep 0.05 m, Table 2 within 10 % of the paper, Theorem 4's bound,
// Lee & Buss failing under constant noise, and the discrete mode's gain mapping.
#include <cmath>
#include <cstdio>

#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/sim/simulator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa::sim;
using ntoa::ScalarKind;

RunResult simulate(const std::string& scene, ntoa::SchemeKind scheme, NoiseKind noise, double gain = -1,
                   Mode mode = Mode::continuous) {
  Scenario sc;
  CHECK_TRUE(builtin_scenario(scene, sc));
  RunOptions o;
  o.scheme = scheme;
  o.noise = noise;
  o.mode = mode;
  o.kp = o.ki = gain;
  return run_simulation(sc, o);
}

constexpr double kSafety = 0.05;

}  // namespace

TEST_GROUP(Reproduction){};

TEST(Reproduction, MvnViolatesTheSafetyDistanceInBothScenes) {
  for (const char* scene : {"point", "window"}) {
    const RunResult r = simulate(scene, ntoa::SchemeKind::mvn, NoiseKind::zero);
    CHECK_FALSE(r.failed);
    CHECK(r.min_distance_m < kSafety);
    CHECK(!r.collision_intervals_s.empty());
  }
  // The window scene's violation lasts about as long as the paper's [2.67, 3.96] s.
  const RunResult w = simulate("window", ntoa::SchemeKind::mvn, NoiseKind::zero);
  const double length = w.collision_intervals_s.front()[1] - w.collision_intervals_s.front()[0];
  CHECK(length > 0.8 && length < 1.8);
}

TEST(Reproduction, AvoidanceSchemesKeepClearWithZeroNoise) {
  for (const char* scene : {"point", "window"}) {
    for (auto scheme : {ntoa::SchemeKind::lee_buss, ntoa::SchemeKind::ntoa}) {
      const RunResult r = simulate(scene, scheme, NoiseKind::zero);
      CHECK_FALSE(r.failed);
      CHECK(r.min_distance_m > kSafety);
    }
  }
}

TEST(Reproduction, NtoaKeepsClearUnderEveryNoise) {
  for (const char* scene : {"point", "window"}) {
    for (NoiseKind n : {NoiseKind::constant, NoiseKind::time_varying, NoiseKind::random}) {
      const RunResult r = simulate(scene, ntoa::SchemeKind::ntoa, n, 1e3);
      CHECK_FALSE(r.failed);
      CHECK(r.min_distance_m > kSafety);
      CHECK(r.max_error_norm_m < 1e-3);
    }
  }
}

TEST(Reproduction, Table2WithinTenPercentOfThePaper) {
  const double paper[3][3] = {
      {9.457e-5, 1.419e-4, 1.893e-4}, {9.466e-6, 1.421e-5, 1.893e-5}, {9.441e-7, 1.425e-6, 1.907e-6}};
  const double gains[3] = {1e3, 1e4, 1e5};
  for (int g = 0; g < 3; ++g) {
    const RunResult r = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::constant, gains[g]);
    CHECK_FALSE(r.failed);
    for (int i = 0; i < 3; ++i) CHECK(std::abs(r.mav_error_m(i) / paper[g][i] - 1.0) <= 0.10);
  }
}

TEST(Reproduction, Theorem4BoundHoldsInSteadyState) {
  const RunResult r = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::time_varying, 1e3);
  const double bound = theorem4_bound(1e3, 1e3, 0.2);
  DOUBLES_EQUAL(2.0 * std::sqrt(3.0 / (1e6 - 4e3)) * 0.2, bound, 1e-15);
  double steady = 0;
  for (const Sample& s : r.samples) {
    if (s.t_s >= 5.0) steady = std::max(steady, s.error_m.norm());
  }
  CHECK(steady > 0);
  CHECK(steady < bound);
}

TEST(Reproduction, LeeBussFailsUnderConstantNoise) {
  const RunResult lb = simulate("point", ntoa::SchemeKind::lee_buss, NoiseKind::constant);
  const RunResult nt = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::constant, 1e3);
  CHECK_TRUE(lb.failed);
  CHECK(lb.final_error_norm_m >= 100 * nt.final_error_norm_m);
}

TEST(Reproduction, DiscreteModeGivesThePapersOrderOfMagnitude) {
  const RunResult d = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::zero, 10, Mode::discrete);
  const RunResult c = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::zero, 10, Mode::continuous);
  CHECK(d.mav_error_m.maxCoeff() > 1e-6 && d.mav_error_m.maxCoeff() < 2e-5);  // paper Table 1: 4.9e-6
  CHECK(c.mav_error_m.maxCoeff() < 1e-10);                                    // tight integration
  const RunResult mvn = simulate("point", ntoa::SchemeKind::mvn, NoiseKind::zero, -1, Mode::discrete);
  CHECK(mvn.final_error_norm_m > 10 * d.final_error_norm_m);  // the feedback-free drift of Fig. 2C
}

TEST(Reproduction, DiscreteGainsBeyondTheEulerLimitArePoleMatched) {
  // kP = kI = 1e5 at 1 kHz: h kP = 100, far beyond forward Euler's limit of 2.
  CHECK_FALSE(ntoa::discrete_loop_is_stable(1e5, 1e5, 1e-3));
  const ntoa::PidGains g = ntoa::pole_matched_discrete_gains(1e5, 1e5, 1e-3);
  CHECK_TRUE(ntoa::discrete_loop_is_stable(g.kp, g.ki, 1e-3));
  DOUBLES_EQUAL(1001.0, g.kp, 1.0);
  DOUBLES_EQUAL(1000.0, g.ki, 1.0);
  // Small h kP: the mapping returns the continuous gains to first order.
  const ntoa::PidGains small = ntoa::pole_matched_discrete_gains(10, 10, 1e-3);
  DOUBLES_EQUAL(10.0, small.kp, 0.1);
  DOUBLES_EQUAL(10.0, small.ki, 0.1);
  const RunResult r = simulate("point", ntoa::SchemeKind::ntoa, NoiseKind::constant, 1e5, Mode::discrete);
  CHECK_TRUE(r.gains_mapped);
  CHECK_FALSE(r.failed);
  CHECK(r.min_distance_m > kSafety);
}

TEST(Reproduction, NoiseModelsMatchThePaper) {
  Scenario point, window;
  builtin_scenario("point", point);
  builtin_scenario("window", window);
  CHECK_TRUE(point.noise(NoiseKind::constant).at(3.0).isApprox(ntoa::Vector3<double>(0.10, 0.15, 0.20)));
  CHECK_TRUE(window.noise(NoiseKind::constant).at(3.0).isApprox(ntoa::Vector3<double>(0.1, 0.2, 0.3)));
  const double t = 0.7;
  CHECK_TRUE(point.noise(NoiseKind::time_varying)
                 .at(t)
                 .isApprox(0.2 * ntoa::Vector3<double>(std::sin(t), std::sin(2 * t), std::sin(3 * t))));
  CHECK_TRUE(window.noise(NoiseKind::time_varying)
                 .at(t)
                 .isApprox(0.2 * ntoa::Vector3<double>(std::cos(t), std::cos(2 * t), std::cos(3 * t))));
  // Random: bounded, deterministic in t, and not constant.
  const NoiseSpec rnd = point.noise(NoiseKind::random);
  double spread = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto d = rnd.at(k * 1e-3);
    CHECK(d.cwiseAbs().maxCoeff() <= rnd.random_bound_mps);
    CHECK_TRUE(d == rnd.at(k * 1e-3));
    spread = std::max(spread, (d - rnd.at(0)).norm());
  }
  CHECK(spread > 0.1);
}

// The fixed-point acceptance: the Q31.32 controller on the built-in scenes, zero noise, kP = kI = 10, 1 kHz,
// keeps d_m > 0.05 m with a MAV error at most 3x the double result plus 1e-6 m, without saturating.
TEST(Reproduction, FixedPointNtoaTracksLikeDouble) {
  for (const char* scene : {"point", "window"}) {
    Scenario sc;
    builtin_scenario(scene, sc);
    RunOptions o;
    o.mode = Mode::discrete;
    o.kp = o.ki = 10;
    const RunResult d = run_simulation(sc, o);
    o.scalar = ScalarKind::fixed;
    const RunResult q = run_simulation(sc, o);
    CHECK_FALSE(q.failed);
    CHECK_FALSE(q.arithmetic_saturated);
    CHECK(q.min_distance_m > kSafety);
    for (int i = 0; i < 3; ++i) CHECK(q.mav_error_m(i) <= 3 * d.mav_error_m(i) + 1e-6);
    std::printf("\n  %s fixed vs double: MAV %.3e vs %.3e m, d_m %.4f vs %.4f m", scene, q.mav_error_m.maxCoeff(),
                d.mav_error_m.maxCoeff(), q.min_distance_m, d.min_distance_m);
  }
}

TEST(Reproduction, ContinuousModeRefusesOtherScalars) {
  Scenario sc;
  builtin_scenario("point", sc);
  RunOptions o;
  o.scalar = ScalarKind::fixed;
  const RunResult r = run_simulation(sc, o);
  CHECK_TRUE(r.failed);
}
