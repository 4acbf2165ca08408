// SPDX-License-Identifier: Apache-2.0
// The damper mode of NtoaController (avoidance/clearance_constraint.hpp): on the PA10's circle past the
// window of the damper mode's tests (plane z = 1.12 m, x in [-0.40, 0.10] m, y in [-0.22, 0.15] m, kP = kI = 1e3), where
// the paper's escape comes below the safety distance, the damper keeps d >= d_s minus the margin of
// clearance_margin.hpp, step by step (the recursion e_{n+1} >= (1 - h k) e_n - c of docs/math.md) and in
// every scalar type; noise at the joints grows the margin as derived; an infeasible constraint says so and
// commands the least-violating velocity (against its closed form); where no row binds the mode changes
// nothing; a controller without the feature, or with bad damper parameters, refuses them.
#include <array>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "ntoa/avoidance/clearance_margin.hpp"
#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/control/joint_limits.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "clearance_window.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3 = ntoa::Vector3<double>;
using Q = ntoa::Vector<double, 7>;
using ntoa::AvoidanceMode;
// The damper mode is compiled in only where named (the default, controller_feature::kDefault, leaves it out).
constexpr unsigned kDamperFeatures = ntoa::controller_feature::kAll;

using ntoa::test::clearance_window;

ntoa::SchemeParams<double> window_params(AvoidanceMode mode, double period_s) {
  double kp = 1e3, ki = 1e3;
  ntoa::map_gains_to_sampled_loop(kp, ki, period_s);
  ntoa::SchemeParams<double> p =
      ntoa::SchemeParams<double>::ntoa(kp, ki, ntoa::kPaperKappa, ntoa::paper_escape_profile());
  p.avoidance = mode;
  return p;
}

// The true distance pairs at theta, in double.
struct Truth {
  ntoa::Pa10Model<double> model = ntoa::pa10_model<double>();
  ntoa::ObstacleSet<double, 1> obstacles;
  ntoa::ChainPose<double, 7> pose;
  ntoa::CriticalPointSet<double, ntoa::Pa10Model<double>::kLinks, 1> points;
  explicit Truth(const ntoa::Obstacle<double>& o) { obstacles.add(o); }
  void move_to(const ntoa::Obstacle<double>& o) { CHECK_TRUE(obstacles.replace(0, o)); }
  double distance(const Q& theta) {
    ntoa::forward_kinematics(model, theta, pose);
    ntoa::find_critical_points(model, pose, obstacles, points);
    return points.min_distance_m();
  }
  // The largest rate at which the joint velocity w moves any pair inside the influence distance.
  double rate_of(const Q& w, double influence_m) const {
    double worst = 0;
    for (int k = 0; k < points.count; ++k) {
      const auto& cp = points.points[static_cast<std::size_t>(k)];
      if (cp.distance_m >= influence_m || !(cp.axis_distance_m > 0)) continue;
      const V3 n = (cp.on_link_m - cp.on_obstacle_m) / cp.axis_distance_m;
      worst = std::max(worst, std::abs(ntoa::critical_point_jacobian_transpose_times(model, pose, cp, n).dot(w)));
    }
    return worst;
  }
  // J^+ delta: the tool moves by delta (J of full rank along the circle).
  Q joint_noise(const V3& delta) const {
    const ntoa::Matrix<double, 3, 7> j = ntoa::end_effector_jacobian(pose);
    return j.transpose() * (j * j.transpose()).inverse() * delta;
  }
};

struct WindowRun {
  double min_distance_m = 1e9;
  double worst_recursion_excess_m = -1e9;  // max over steps of (1 - h k) e_n - c_n - e_{n+1}: <= 0 is the claim
  double noise_rate_mps = 0;               // the largest distance rate of the joint noise
  double speed_sum_radps = 0;              // the largest sum_j |qd_j| of the realised joint velocity
  double obstacle_speed_mps = 0;           // the obstacle's largest speed
  ntoa::ClearanceMargin margin{};
  long infeasible_steps = 0, active_steps = 0, unsolved_steps = 0, dropped_steps = 0;
  double mav_error_m = 0;
};

// How the obstacle moves: at its own velocity (Obstacle::velocity_mps) until `until_s`, then not at all;
// the controller is told the velocity, or (told_velocity false) only the positions.
struct Motion {
  double until_s = 0;
  bool told_velocity = true;
  // The obstacle at t (the true one) and as the controller is given it.
  ntoa::Obstacle<double> at(const ntoa::Obstacle<double>& start, double t) const {
    const bool moving = t < until_s;
    return start.translated(std::min(t, until_s) * start.velocity_mps)
        .moving_at(moving ? start.velocity_mps : V3::Zero());
  }
  ntoa::Obstacle<double> given(const ntoa::Obstacle<double>& true_one) const {
    return told_velocity ? true_one : true_one.moving_at(V3::Zero());
  }
};

// The discrete loop at rate_hz in the controller's Scalar (the plant in double), `joint_noise_mps` added
// at the joints as J^+ delta after the command; the obstacle moving as `motion` says.
template <typename Scalar>
WindowRun run_window(AvoidanceMode mode, double rate_hz = 1000, const V3& joint_noise_mps = V3::Zero(),
                     const ntoa::Obstacle<double>& window = clearance_window(), const Motion& motion = Motion{}) {
  const double h = 1.0 / rate_hz;
  const ntoa::SchemeParams<double> params = window_params(mode, h);
  ntoa::NtoaController<ntoa::Pa10Model<Scalar>, 1, ntoa::kPositionTask, kDamperFeatures> c;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(window.cast<Scalar>());
  CHECK_TRUE(c.configure(ntoa::pa10_model<Scalar>(), params.template cast<Scalar>(), obstacles) ==
             ntoa::ConfigStatus::ok);
  Truth truth(window);
  const ntoa::CirclePath path = ntoa::paper_circle();
  const ntoa::DamperParams<double>& damper = params.damper;
  const double k = damper.gain_xi / (damper.influence_m - damper.safe_m);
  const double radius = ntoa::turning_radius_m(truth.model, damper);
  WindowRun run;
  Q theta = ntoa::paper_initial_joints();
  double e_previous = truth.distance(theta) - damper.safe_m, c_previous = 0;
  const long steps = std::lround(path.duration_s * rate_hz);
  for (long n = 0; n <= steps; ++n) {
    const double t = static_cast<double>(n) * h;
    const ntoa::Obstacle<double> obstacle = motion.at(window, t);
    truth.move_to(obstacle);
    CHECK_TRUE(c.set_obstacle(0, motion.given(obstacle).template cast<Scalar>()) == ntoa::ConfigStatus::ok);
    const double obstacle_speed = std::sqrt(obstacle.velocity_mps.squaredNorm());
    const ntoa::StepInput<Scalar, 7> in{ntoa::scalar_cast<Scalar>(theta), ntoa::scalar_cast<Scalar>(path.position_m(t)),
                                        ntoa::scalar_cast<Scalar>(path.velocity_mps(t))};
    const auto r = c.step(in, ntoa::ScalarTraits<Scalar>::from_double(h));
    CHECK_TRUE(r.status != ntoa::StepStatus::invalid_input);
    run.infeasible_steps += r.has(ntoa::StepCondition::clearance_infeasible) ? 1 : 0;
    run.unsolved_steps += r.has(ntoa::StepCondition::clearance_unsolved) ? 1 : 0;
    run.dropped_steps += r.has(ntoa::StepCondition::clearance_rows_dropped) ? 1 : 0;
    run.active_steps += r.has(ntoa::StepCondition::clearance_active) ? 1 : 0;
    run.mav_error_m = std::max(run.mav_error_m, ntoa::scalar_cast<double>(r.error_m).cwiseAbs().maxCoeff());
    const double d = truth.distance(theta);  // also leaves the pose of theta in `truth`
    const double e = d - damper.safe_m;
    if (n > 0 && e_previous < 0.5 * (damper.influence_m - damper.safe_m)) {
      run.worst_recursion_excess_m = std::max(run.worst_recursion_excess_m, (1 - h * k) * e_previous - c_previous - e);
    }
    run.min_distance_m = std::min(run.min_distance_m, d);
    const Q noise = truth.joint_noise(joint_noise_mps);
    const Q realised = ntoa::scalar_cast<double>(r.qd_radps) + noise;
    const double noise_rate = truth.rate_of(noise, damper.influence_m), speed_sum = realised.cwiseAbs().sum();
    run.noise_rate_mps = std::max(run.noise_rate_mps, noise_rate);
    run.speed_sum_radps = std::max(run.speed_sum_radps, speed_sum);
    run.obstacle_speed_mps = std::max(run.obstacle_speed_mps, obstacle_speed);
    c_previous = ntoa::clearance_margin(damper, h, radius, speed_sum, noise_rate, obstacle_speed).per_period_m;
    e_previous = e;
    theta += h * realised;
  }
  run.margin =
      ntoa::clearance_margin(damper, h, radius, run.speed_sum_radps, run.noise_rate_mps, run.obstacle_speed_mps);
  return run;
}

void print(const char* what, const WindowRun& r) {
  std::printf(
      "\n  %s: d_m %.6f m, margin %.2e m (c %.2e m, S %.2f rad/s, B %.1f m/s^2, nu %.2e m/s), worst recursion "
      "excess %.2e m, MAV e %.2e m, active %ld, infeasible %ld",
      what, r.min_distance_m, r.margin.margin_m, r.margin.per_period_m, r.speed_sum_radps, r.margin.curvature_mps2,
      r.noise_rate_mps, r.worst_recursion_excess_m, r.mav_error_m, r.active_steps, r.infeasible_steps);
}

// The PA10 near the paper's point obstacle: one critical point (the tool link's) 0.03 m from it.
struct NearTool {
  Q theta = ntoa::paper_initial_joints();
  ntoa::Pa10Model<double> model = ntoa::pa10_model<double>();
  ntoa::ObstacleSet<double, 1> obstacles;
  V3 tip;
  NearTool() {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, theta, pose);
    tip = pose.end_effector_m();
    obstacles.add(ntoa::Obstacle<double>::point(tip + V3(0.03, 0, 0)));
  }
};

}  // namespace

TEST_GROUP(Clearance){};

TEST(Clearance, TheDamperKeepsTheSafetyDistanceWhereThePaperEscapeDoesNot) {
  const WindowRun escape = run_window<double>(AvoidanceMode::escape);
  const WindowRun damper = run_window<double>(AvoidanceMode::damper);
  print("escape, double", escape);
  print("damper, double", damper);
  CHECK(escape.min_distance_m < ntoa::kSafetyDistance_m - 0.004);  // the 0.0436 m (continuous time)
  CHECK(escape.worst_recursion_excess_m > 0);                      // the check tells a scheme without the constraint
  CHECK_TRUE(damper.margin.valid);
  CHECK(damper.min_distance_m >= ntoa::kSafetyDistance_m - damper.margin.margin_m);
  CHECK(damper.worst_recursion_excess_m <= 0);
  CHECK(damper.active_steps > 0);
  LONGS_EQUAL(0, damper.infeasible_steps);
}

TEST(Clearance, TheDamperHoldsInFloatAndQ31_32) {
  const WindowRun f = run_window<float>(AvoidanceMode::damper);
  const WindowRun q = run_window<ntoa::Q32>(AvoidanceMode::damper);
  print("damper, float", f);
  print("damper, Q31.32", q);
  for (const WindowRun* r : {&f, &q}) {
    CHECK(r->min_distance_m >= ntoa::kSafetyDistance_m - r->margin.margin_m);
    CHECK(r->worst_recursion_excess_m <= 0);
    LONGS_EQUAL(0, r->infeasible_steps);
  }
}

// A window of the random family (reproduce --extended, seed 19) 1.00 m up, below the circle, whose edge the
// PA10's forearm comes to lie nearly parallel to: its distance's nearest pair alternates between the ends of
// the link from step to step. With a row on the nearest pair alone the distance zigzagged down to 0.0185 m
// against a margin of 1.8 mm; a row per distance branch (distance_branches.hpp) holds it.
TEST(Clearance, AWindowEdgeNearlyParallelToALinkIsHeldByARowPerBranch) {
  const double z = 1.0044591830017393, x0 = -0.20917446933410724, x1 = 0.1766314954529515;
  const double y0 = -0.3236160680071834, y1 = 0.06218989677987535;
  const ntoa::Obstacle<double> window = ntoa::Obstacle<double>::window_in_plane_z(z, x0, x1, y0, y1);
  const WindowRun r = run_window<double>(AvoidanceMode::damper, 1000, V3::Zero(), window);
  print("damper, a window edge parallel to a link", r);
  CHECK_TRUE(r.margin.valid);
  CHECK(r.min_distance_m >= ntoa::kSafetyDistance_m - r.margin.margin_m);
  CHECK(r.worst_recursion_excess_m <= 0);
  LONGS_EQUAL(0, r.infeasible_steps);
  LONGS_EQUAL(0, r.unsolved_steps);
  LONGS_EQUAL(0, r.dropped_steps);
}

// A point obstacle that comes at the PA10's tool at 0.3 m/s from 0.25 m away, for 1 s (0.3 m: past where
// the tool was), then stops. Told the obstacle's velocity, the damper's rows ask for the rate at which it
// comes closer (velocity_damper.hpp) and hold d_s in every scalar type, the recursion with it; given the
// positions alone (a still obstacle at each step) the damper lets the obstacle in: the distance falls to
// where the arm's retreat k |e| matches the obstacle's 0.3 m/s, and the recursion fails.
TEST(Clearance, AnObstacleMovingIntoTheArmIsHeldOffWhenTheDamperIsToldItsVelocity) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), ntoa::paper_initial_joints(), pose);
  const V3 tip = pose.end_effector_m(), towards(0, 1, 0);
  const ntoa::Obstacle<double> point = ntoa::Obstacle<double>::point(tip - 0.25 * towards).moving_at(0.3 * towards);
  const ntoa::Obstacle<double> sphere =
      ntoa::Obstacle<double>::sphere(tip - 0.30 * towards, 0.05).moving_at(0.3 * towards);
  const WindowRun told = run_window<double>(AvoidanceMode::damper, 1000, V3::Zero(), point, Motion{1.0, true});
  const WindowRun told_f = run_window<float>(AvoidanceMode::damper, 1000, V3::Zero(), point, Motion{1.0, true});
  const WindowRun told_q = run_window<ntoa::Q32>(AvoidanceMode::damper, 1000, V3::Zero(), point, Motion{1.0, true});
  const WindowRun told_sphere = run_window<double>(AvoidanceMode::damper, 1000, V3::Zero(), sphere, Motion{1.0, true});
  const WindowRun positions_only =
      run_window<double>(AvoidanceMode::damper, 1000, V3::Zero(), point, Motion{1.0, false});
  print("moving point, told its velocity, double", told);
  print("moving point, told its velocity, float", told_f);
  print("moving point, told its velocity, Q31.32", told_q);
  print("moving sphere, told its velocity, double", told_sphere);
  print("moving point, positions only, double", positions_only);
  // Float rounds the moving obstacle's coordinates afresh each step, each to within half an ulp (2^-24 m
  // below 2 m), so the obstacle it holds off lies up to sqrt(3) 2^-24 m from the true one at either end of a
  // step: the recursion may be missed by twice that, 2.1e-7 m (aarch64 measured 3.7e-8 m, x86-64 none).
  // Double and Q31.32 are held to 0.
  const double float_rounding_m = 2 * std::sqrt(3.0) * std::ldexp(1.0, -24);
  for (const WindowRun* r : {&told, &told_f, &told_q, &told_sphere}) {
    DOUBLES_EQUAL(0.3, r->obstacle_speed_mps, 1e-12);
    CHECK(r->worst_recursion_excess_m <= (r == &told_f ? float_rounding_m : 0.0));
    CHECK(r->min_distance_m >= ntoa::kSafetyDistance_m - 1e-4);  // measured: within 0.1 mm of d_s, not the margin
    CHECK(r->active_steps > 0);
    LONGS_EQUAL(0, r->infeasible_steps);
    LONGS_EQUAL(0, r->unsolved_steps);
  }
  CHECK(positions_only.worst_recursion_excess_m > 1e-4);
  CHECK(positions_only.min_distance_m < ntoa::kSafetyDistance_m - 0.02);  // measured: 8.5 mm, a fifth of d_s
  // (the margins here, from the runs' S of 14 to 19 rad/s, are vacuous: the arm dodges at full speed)
}

// Noise at the joints is invisible to the constraint: the violation may grow, by at most nu / k.
TEST(Clearance, NoiseAtTheJointsGrowsTheMarginByItsRate) {
  const WindowRun noisy = run_window<double>(AvoidanceMode::damper, 1000, V3(0.02, -0.02, 0.02));
  print("damper, joint noise 0.02 m/s", noisy);
  CHECK(noisy.noise_rate_mps > 0.01);
  CHECK(noisy.min_distance_m >= ntoa::kSafetyDistance_m - noisy.margin.margin_m);
  CHECK(noisy.worst_recursion_excess_m <= 0);
}

// The tool link 0.03 m from a point, inside d_s = 0.05 m, with d_i' - d_s = 0.01 m: the damper asks for
// the rate xi (d_s - d) / (d_i' - d_s) away from it. With xi set so that it asks for 1.05 and 50 times the
// best rate the velocity bounds allow, max over the box of c^T qd = sum_j |c_j| qd_max_j (one row), no
// command meets it: the step says so and commands the least-violating velocity, that best rate.
TEST(Clearance, AnInfeasibleClearanceSaysSoAndCommandsTheLeastViolatingVelocity) {
  const NearTool s;
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, s.theta, pose);
  ntoa::CriticalPointSet<double, ntoa::Pa10Model<double>::kLinks, 1> points;
  ntoa::find_critical_points(s.model, pose, s.obstacles, points);
  const auto& cp = points.points[static_cast<std::size_t>(points.nearest)];
  const V3 n = (cp.on_link_m - cp.on_obstacle_m) / cp.axis_distance_m;
  const Q row = ntoa::critical_point_jacobian_transpose_times(s.model, pose, cp, n);
  const double best_rate = row.cwiseAbs().dot(s.model.joint_velocity_max_radps);
  for (const double factor : {1.05, 50.0}) {
    ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, kDamperFeatures> c;
    ntoa::SchemeParams<double> p = ntoa::SchemeParams<double>::ntoa(10, 10, 0, ntoa::paper_escape_profile());
    p.avoidance = AvoidanceMode::damper;
    p.damper = {factor * best_rate * 0.01 / (0.05 - cp.distance_m), 0.06, 0.05};
    CHECK_TRUE(c.configure(s.model, p, s.obstacles) == ntoa::ConfigStatus::ok);
    const auto r = c.step({s.theta, s.tip, V3::Zero()}, 1e-3);
    const double required = ntoa::damper_bound(p.damper, cp.distance_m);
    std::printf(
        "\n  infeasible: required %.4f m/s, best within the bounds %.4f m/s, commanded %.4f m/s, reported shortfall "
        "%.4f m/s",
        required, best_rate, row.dot(r.qd_radps), c.last_clearance_violation_mps());
    CHECK_TRUE(r.status == ntoa::StepStatus::unsafe);
    CHECK_TRUE(r.has(ntoa::StepCondition::clearance_infeasible));
    CHECK_TRUE(r.has(ntoa::StepCondition::velocity_saturated));  // the command sits on the velocity limits
    LONGS_EQUAL(1, r.clearance_rows);
    DOUBLES_EQUAL(factor * best_rate, required, 1e-9 * required);
    DOUBLES_EQUAL(best_rate, row.dot(r.qd_radps), 1e-6 * best_rate);
    DOUBLES_EQUAL(required - best_rate, c.last_clearance_violation_mps(), 1e-6 * required);
    CHECK((r.qd_radps.cwiseAbs() - s.model.joint_velocity_max_radps).maxCoeff() <= 0);
  }
}

// Far from every obstacle no row exists: the command is the paper's tracking command J^+ v_task.
TEST(Clearance, WhereNoRowBindsTheCommandIsThePapersTrackingCommand) {
  const NearTool s;
  ntoa::ObstacleSet<double, 1> far;
  far.add(ntoa::Obstacle<double>::point(s.tip + V3(1.5, 1.5, 0)));
  ntoa::SchemeParams<double> p = ntoa::SchemeParams<double>::ntoa(10, 10, 0, ntoa::paper_escape_profile());
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, kDamperFeatures> paper, damper;
  CHECK_TRUE(paper.configure(s.model, p, far) == ntoa::ConfigStatus::ok);
  p.avoidance = AvoidanceMode::damper;
  CHECK_TRUE(damper.configure(s.model, p, far) == ntoa::ConfigStatus::ok);
  const ntoa::StepInput<double, 7> in{s.theta, s.tip + V3(0.01, -0.01, 0.02), V3(0.05, 0, 0)};
  const auto a = paper.step(in, 1e-3), b = damper.step(in, 1e-3);
  CHECK_TRUE(b.status == ntoa::StepStatus::ok);
  CHECK_FALSE(b.has(ntoa::StepCondition::velocity_saturated));
  CHECK_FALSE(b.has(ntoa::StepCondition::joint_limits_active));
  LONGS_EQUAL(0, b.clearance_rows);
  CHECK((a.qd_radps - b.qd_radps).cwiseAbs().maxCoeff() < 1e-12);
}

// A joint the damper mode's QP holds at the joint-limit term's braking bound sets joint_limits_active (as the
// escape mode's joint-limit term does on the same step), not velocity_saturated: joint 0 just below its
// upper limit, the tracking command asking 0.05 rad/s of it (every joint within its velocity limit), no
// obstacle near.
TEST(Clearance, AJointHeldAtItsBrakingBoundSaysSo) {
  const NearTool s;
  ntoa::ObstacleSet<double, 1> far;
  far.add(ntoa::Obstacle<double>::point(s.tip + V3(1.5, 1.5, 0)));
  Q theta = s.theta;
  theta(0) = s.model.joint_max_rad(0) - 2e-4;
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  // The tool velocity whose tracking command J^+ v moves joint 0 most, scaled to 0.05 rad/s on joint 0.
  const ntoa::Matrix<double, 3, 7> j = ntoa::end_effector_jacobian(pose);
  const Eigen::Matrix3d gram_inverse = (j * j.transpose()).inverse();
  const V3 u = gram_inverse * j.col(0);
  const V3 v = 0.05 / (j.transpose() * gram_inverse * u)(0) * u;
  const ntoa::StepInput<double, 7> in{theta, pose.end_effector_m(), v};
  ntoa::SchemeParams<double> p = ntoa::SchemeParams<double>::ntoa(10, 10, 0, ntoa::paper_escape_profile());
  p.keep_joint_limits = true;
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, kDamperFeatures> escape, damper;
  CHECK_TRUE(escape.configure(s.model, p, far) == ntoa::ConfigStatus::ok);
  p.avoidance = AvoidanceMode::damper;
  CHECK_TRUE(damper.configure(s.model, p, far) == ntoa::ConfigStatus::ok);
  const auto a = escape.step(in, 1e-3), b = damper.step(in, 1e-3);
  const double braking = ntoa::joint_velocity_bounds(s.model, theta, 1e-3).upper_radps(0);
  const Q tracking = j.transpose() * gram_inverse * v;
  std::printf(
      "\n  joint 0 %.0e rad below its limit, tracking asks %.2f rad/s (largest share of a limit %.2f): braking bound "
      "%.4f "
      "rad/s, commanded %.4f (escape mode), %.4f (damper mode)",
      2e-4, tracking(0), tracking.cwiseQuotient(s.model.joint_velocity_max_radps).cwiseAbs().maxCoeff(), braking,
      a.qd_radps(0), b.qd_radps(0));
  CHECK(braking < tracking(0) && tracking.cwiseQuotient(s.model.joint_velocity_max_radps).cwiseAbs().maxCoeff() < 1);
  CHECK_TRUE(a.has(ntoa::StepCondition::joint_limits_active));
  CHECK_TRUE(b.has(ntoa::StepCondition::joint_limits_active));
  CHECK_FALSE(b.has(ntoa::StepCondition::velocity_saturated));
  CHECK(b.qd_radps(0) <= braking + 1e-12);
  DOUBLES_EQUAL(braking, b.qd_radps(0), 1e-9);
}

TEST(Clearance, BadDamperParametersAndAControllerWithoutTheFeatureRefuseTheMode) {
  const NearTool s;
  ntoa::SchemeParams<double> p = ntoa::SchemeParams<double>::ntoa(10, 10, 0, ntoa::paper_escape_profile());
  p.avoidance = AvoidanceMode::damper;
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, ntoa::controller_feature::kPaperScheme>
      paper_only;
  CHECK_TRUE(paper_only.configure(s.model, p, s.obstacles) == ntoa::ConfigStatus::invalid_params);
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1> default_features;
  CHECK_TRUE(default_features.configure(s.model, p, s.obstacles) == ntoa::ConfigStatus::invalid_params);
  CHECK_TRUE(decltype(default_features)::refused_field(p) == ntoa::ParamsField::damper_not_compiled);
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, kDamperFeatures> c;
  for (const ntoa::DamperParams<double>& bad :
       {ntoa::DamperParams<double>{0.0, 0.2, 0.05}, ntoa::DamperParams<double>{0.5, 0.05, 0.05},
        ntoa::DamperParams<double>{0.5, 0.2, -0.01}}) {
    p.damper = bad;
    CHECK_TRUE(c.configure(s.model, p, s.obstacles) == ntoa::ConfigStatus::invalid_params);
    CHECK_TRUE(decltype(c)::refused_field(p) == ntoa::ParamsField::damper);
  }
  p.avoidance = AvoidanceMode::escape;  // the escape mode does not read the damper's parameters
  CHECK_TRUE(c.configure(s.model, p, s.obstacles) == ntoa::ConfigStatus::ok);
}

// The branch list keeps the nearest Capacity pairs in distance order, a pair it holds not twice, and counts
// the offers that found no room.
