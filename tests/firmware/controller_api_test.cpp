// SPDX-License-Identifier: Apache-2.0
// The controller's API contract: a const evaluation is pure, obstacles are a runtime input that keeps the
// scheme's state, spheres and capsules measure to their surfaces, and the verdict of a step is its own
// (the fixed-point saturation of one controller never shows in another's).
#include <cmath>
#include <cstring>
#include <limits>

#include "ntoa/ntoa.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "pa10_tool_tip.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using V3d = ntoa::Vector3<double>;
using Qd = ntoa::Vector<double, 7>;
const ntoa::EscapeProfile<double> kEscape{0.20, 0.05, 2.0};

Qd initial_joints() { return ntoa::paper_initial_joints(); }
V3d tool_tip(const Qd& q) { return ntoa::test::pa10_tool_tip(q); }

template <typename Scalar>
bool bit_identical(const ntoa::Vector<Scalar, 7>& a, const ntoa::Vector<Scalar, 7>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(Scalar) * 7) == 0;
}

template <typename Scalar, int Capacity = 1>
using Controller = ntoa::NtoaController<ntoa::Pa10Model<Scalar>, Capacity>;

template <typename Scalar>
ntoa::StepInput<Scalar, 7> input(const Qd& q, const V3d& target) {
  return {ntoa::scalar_cast<Scalar>(q), ntoa::scalar_cast<Scalar>(target), ntoa::Vector3<Scalar>::Zero()};
}

// A const evaluation gives the same bits however often it runs, leaves the next step as it would have been,
// and equals the step it anticipates (both start the SVD from the factor of the last step).
template <typename Scalar>
void check_pure_evaluation() {
  Controller<Scalar> c, twin;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(ntoa::Obstacle<Scalar>::point(ntoa::scalar_cast<Scalar>(V3d(-0.29, -0.06, 0.72))));
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape).template cast<Scalar>();
  CHECK_TRUE(c.configure(ntoa::pa10_model<Scalar>(), params, obstacles) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(twin.configure(ntoa::pa10_model<Scalar>(), params, obstacles) == ntoa::ConfigStatus::ok);
  const Scalar h = ntoa::lit<Scalar>(1e-3);
  Qd q = initial_joints();
  const V3d target = tool_tip(q) + V3d(0.01, -0.02, 0.005);
  typename Controller<Scalar>::Workspace ws;
  for (int k = 0; k < 20; ++k) {
    const auto in = input<Scalar>(q, target);
    typename Controller<Scalar>::Result first, again;
    c.evaluate(in, c.integral_m_s(), ws, first);
    c.evaluate(in, c.integral_m_s(), ws, again);  // the same workspace, warm from the first call
    CHECK_TRUE(bit_identical<Scalar>(first.qd_radps, again.qd_radps));
    LONGS_EQUAL(first.svd_sweeps, again.svd_sweeps);
    const auto stepped = c.step(in, h);
    const auto untouched = twin.step(in, h);  // the twin never evaluates
    CHECK_TRUE(bit_identical<Scalar>(stepped.qd_radps, untouched.qd_radps));
    CHECK_TRUE(bit_identical<Scalar>(stepped.qd_radps, first.qd_radps));
    q += 1e-3 * ntoa::scalar_cast<double>(stepped.qd_radps);
  }
}

}  // namespace

TEST_GROUP(ControllerApi){};

TEST(ControllerApi, ConstEvaluationIsPureInEveryScalar) {
  check_pure_evaluation<double>();
  check_pure_evaluation<float>();
  check_pure_evaluation<ntoa::Q32>();
}

// An obstacle approaches the arm along a line, replaced every cycle: until the escape activates, the
// controller that follows it commands exactly what a controller without obstacles commands (the integral
// and the warm SVD survive the updates); afterwards the escape moves the arm away.
TEST(ControllerApi, AnObstacleMovedEveryCycleKeepsTheIntegralAndTheTracking) {
  Controller<double> moving, free_arm;
  ntoa::ObstacleSet<double, 1> one, none;
  const V3d start(-0.29, -0.06, 1.40);  // 0.6 m above the obstacle of the paper's point scene
  one.add(ntoa::Obstacle<double>::point(start));
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape);
  CHECK_TRUE(moving.configure(ntoa::pa10_model<double>(), params, one) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(free_arm.configure(ntoa::pa10_model<double>(), params, none) == ntoa::ConfigStatus::ok);
  Qd q_moving = initial_joints(), q_free = initial_joints();
  const V3d centre = tool_tip(q_moving) + V3d(0.02, 0, 0);
  int escape_from = -1;
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k;
    const V3d rd = centre + 0.02 * V3d(std::cos(t), std::sin(t), 0), rd_dot = 0.02 * V3d(-std::sin(t), std::cos(t), 0);
    const V3d obstacle = start + t * V3d(0, 0, -0.25);  // 0.25 m/s downward
    CHECK_TRUE(moving.set_obstacle(0, ntoa::Obstacle<double>::sphere(obstacle, 0.01)) == ntoa::ConfigStatus::ok);
    const auto a = moving.step({q_moving, rd, rd_dot}, 1e-3);
    const auto b = free_arm.step({q_free, rd, rd_dot}, 1e-3);
    if (escape_from < 0 && a.has(ntoa::StepCondition::escape_active)) escape_from = k;
    if (escape_from < 0) {
      CHECK_TRUE(bit_identical<double>(a.qd_radps, b.qd_radps));
      CHECK_TRUE(moving.integral_m_s() == free_arm.integral_m_s());
    }
    q_moving += 1e-3 * a.qd_radps;
    q_free += 1e-3 * b.qd_radps;
  }
  CHECK(escape_from > 100);  // the obstacle needs time to come within d1
  CHECK(escape_from < 3000);
  CHECK((q_moving - q_free).norm() > 1e-3);  // and then the escape acts
}

TEST(ControllerApi, AnInvalidObstacleUpdateIsRefusedAndThePreviousSetStays) {
  Controller<double, 2> c;
  ntoa::ObstacleSet<double, 2> set;
  set.add(ntoa::Obstacle<double>::point(V3d(-0.29, -0.06, 0.72)));
  CHECK_TRUE(c.set_obstacles(set) == ntoa::ConfigStatus::not_configured);
  CHECK_TRUE(c.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape), set) ==
             ntoa::ConfigStatus::ok);
  const auto before = c.step({initial_joints(), tool_tip(initial_joints()) + V3d(0.01, 0, 0), V3d::Zero()}, 1e-3);
  const V3d integral = c.integral_m_s();
  CHECK(integral.norm() > 0);
  const auto unchanged = [&] {  // after a refusal: the same obstacle, the same state
    CHECK_TRUE(c.obstacles()[0].kind == ntoa::ObstacleKind::point);
    CHECK_TRUE(c.obstacles()[0].edges[0].a_m == V3d(-0.29, -0.06, 0.72));
    CHECK_TRUE(c.integral_m_s() == integral);
  };
  auto bad = ntoa::Obstacle<double>::sphere(V3d(0, 0, 1), -0.1);  // negative radius
  CHECK_TRUE(c.set_obstacle(0, bad) == ntoa::ConfigStatus::invalid_obstacle);
  unchanged();
  CHECK_TRUE(c.set_obstacle(1, ntoa::Obstacle<double>::point(V3d(0, 0, 1))) == ntoa::ConfigStatus::invalid_obstacle);
  unchanged();
  bad = ntoa::Obstacle<double>::point(V3d(0, std::nan(""), 1));
  CHECK_TRUE(c.set_obstacle(0, bad) == ntoa::ConfigStatus::invalid_obstacle);
  unchanged();
  bad = ntoa::Obstacle<double>::point(V3d(0, 0, 1));
  bad.edges[0].b_m = V3d(0, 0, 2);  // a point whose edge has length
  CHECK_TRUE(c.set_obstacle(0, bad) == ntoa::ConfigStatus::invalid_obstacle);
  unchanged();
  bad = ntoa::Obstacle<double>::point(V3d(0, 0, 1)).moving_at(V3d(0, std::numeric_limits<double>::infinity(), 0));
  CHECK_TRUE(c.set_obstacle(0, bad) == ntoa::ConfigStatus::invalid_obstacle);  // a velocity that is not finite
  unchanged();
  CHECK_TRUE(c.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(-1, 10, 1, kEscape), set) ==
             ntoa::ConfigStatus::invalid_params);  // a refused reconfiguration changes nothing either
  CHECK_TRUE(c.configured());
  unchanged();
  ntoa::ObstacleSet<double, 2> replacement;
  replacement.add(ntoa::Obstacle<double>::capsule(V3d(0, 0, 1), V3d(0.1, 0, 1), 0.05));
  ntoa::Obstacle<double> broken_window = ntoa::Obstacle<double>::window_in_plane_z(1.1, -0.4, 0.1, -0.2, 0.2);
  broken_window.edge_count = 3;
  CHECK_FALSE(replacement.add(broken_window));  // the set itself refuses it
  CHECK_TRUE(c.set_obstacles(replacement) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(c.set_obstacles(set) == ntoa::ConfigStatus::ok);  // and back: only obstacles changed
  CHECK_TRUE(c.integral_m_s() == integral);
  LONGS_EQUAL(1, c.obstacles().size());
  CHECK_TRUE(c.obstacles()[0].kind == ntoa::ObstacleKind::point);
  DOUBLES_EQUAL(before.min_distance_m,
                c.evaluate({initial_joints(), V3d::Zero(), V3d::Zero()}, integral).min_distance_m, 0.0);
}

// Spheres, capsules and link radii: the distance is between surfaces, the centre-line distance minus both
// radii; overlapping surfaces are contact and the step's verdict is unsafe.
TEST(ControllerApi, SpheresCapsulesAndLinkRadiiMeasureToTheSurface) {
  auto model = ntoa::pa10_model<double>();
  ntoa::ChainPose<double, 7> pose;
  const Qd q = initial_joints();
  ntoa::forward_kinematics(model, q, pose);
  const auto forearm = ntoa::link_segment_in_world(pose, model.links[2]);
  const V3d mid = 0.5 * (forearm.a_m + forearm.b_m);
  const V3d axis = (forearm.b_m - forearm.a_m).normalized();
  const V3d normal = axis.cross(V3d::UnitZ()).normalized();  // perpendicular to the forearm
  const V3d centre = mid + 0.3 * normal;
  model.links[2].radius_m = 0.04;
  const struct {
    ntoa::Obstacle<double> obstacle;
    double expected_m;
  } cases[] = {{ntoa::Obstacle<double>::point(centre), 0.3 - 0.04},
               {ntoa::Obstacle<double>::sphere(centre, 0.1), 0.3 - 0.1 - 0.04},
               {ntoa::Obstacle<double>::capsule(centre - 0.2 * axis, centre + 0.2 * axis, 0.05), 0.3 - 0.05 - 0.04},
               {ntoa::Obstacle<double>::sphere(centre, 0.29), -0.03}};
  for (const auto& c : cases) {
    Controller<double> controller;
    ntoa::ObstacleSet<double, 1> set;
    CHECK_TRUE(set.add(c.obstacle));
    CHECK_TRUE(controller.configure(model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape), set) ==
               ntoa::ConfigStatus::ok);
    const auto r = controller.step({q, tool_tip(q), V3d::Zero()}, 1e-3);
    // The other links are farther from this obstacle than the forearm is.
    LONGS_EQUAL(2, r.nearest_link);
    DOUBLES_EQUAL(c.expected_m, r.min_distance_m, 1e-12);
    CHECK_EQUAL(c.expected_m <= 0, r.has(ntoa::StepCondition::contact));
    CHECK_EQUAL(c.expected_m <= 0, r.status == ntoa::StepStatus::unsafe);
  }
  model.links[1].radius_m = -0.01;
  CHECK_FALSE(model.is_valid());
}

// Two fixed-point controllers: one clamps a value in a step, the other's verdicts and reset() stay its own.
TEST(ControllerApi, ArithmeticSaturationBelongsToTheStepAndTheController) {
  using Q = ntoa::Q32;
  Controller<Q> wild, calm;
  ntoa::ObstacleSet<Q, 1> none;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 0, kEscape).cast<Q>();
  CHECK_TRUE(wild.configure(ntoa::pa10_model<Q>(), params, none) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(calm.configure(ntoa::pa10_model<Q>(), params, none) == ntoa::ConfigStatus::ok);
  const Qd q = initial_joints();
  const auto far = input<Q>(q, V3d(3e8, 0, 0));  // kP e = 3e9 > 2^31: clamped
  const auto near = input<Q>(q, tool_tip(q) + V3d(0.001, 0, 0));
  Q::clear_saturation();
  const auto clamped = wild.step(far, ntoa::lit<Q>(1e-3));
  CHECK_TRUE(clamped.has(ntoa::StepCondition::arithmetic_saturated));
  CHECK_TRUE(clamped.status == ntoa::StepStatus::unsafe);
  LONGS_EQUAL(1, wild.arithmetic_saturated_steps());
  const auto fine = calm.step(near, ntoa::lit<Q>(1e-3));
  CHECK_FALSE(fine.has(ntoa::StepCondition::arithmetic_saturated));
  calm.reset();
  LONGS_EQUAL(1, wild.arithmetic_saturated_steps());
  CHECK_TRUE(Q::saturation_occurred());  // the sticky flag still tells the caller that something clamped
  const auto next = wild.step(near, ntoa::lit<Q>(1e-3));
  CHECK_FALSE(next.has(ntoa::StepCondition::arithmetic_saturated));  // per step
  LONGS_EQUAL(1, wild.arithmetic_saturated_steps());
  wild.reset();
  LONGS_EQUAL(0, wild.arithmetic_saturated_steps());
}

// A clamp in the integral's update (here the only place the error overflows: kP = kI = 0) is the step's.
TEST(ControllerApi, AClampInTheIntegralUpdateIsReportedByItsStep) {
  using Q = ntoa::Q32;
  Controller<Q> c;
  ntoa::ObstacleSet<Q, 1> none;
  CHECK_TRUE(c.configure(ntoa::pa10_model<Q>(), ntoa::SchemeParams<double>::ntoa(0, 0, 0, kEscape).cast<Q>(), none) ==
             ntoa::ConfigStatus::ok);
  const auto far = input<Q>(initial_joints(), V3d(9e8, 0, 0));  // e = -9e8 m: the sum passes -2^31 on the third step
  for (int k = 1; k <= 3; ++k) {
    const auto r = c.step(far, ntoa::lit<Q>(1e-3));
    CHECK_EQUAL(k == 3, r.has(ntoa::StepCondition::arithmetic_saturated));
    CHECK_EQUAL(k == 3, r.status == ntoa::StepStatus::unsafe);
  }
  LONGS_EQUAL(1, c.arithmetic_saturated_steps());
}
