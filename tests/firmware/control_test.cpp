// SPDX-License-Identifier: Apache-2.0
// The scheme family of eq. (6)-(7): task tracking, the closed-form error dynamics of NTOA, the three
// schemes' parameters, saturation, configuration errors and every kind of bad input.
#include <cmath>
#include <cstdio>
#include <limits>

#include "ntoa/ntoa.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "pa10_tool_tip.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using Controller = ntoa::NtoaController<ntoa::Pa10Model<double>, 2>;
using V3 = ntoa::Vector3<double>;
using Q = ntoa::Vector<double, 7>;

const ntoa::EscapeProfile<double> kEscape{0.20, 0.05, 2.0};

Q initial_joints() { return ntoa::paper_initial_joints(); }
V3 end_effector(const Q& q) { return ntoa::test::pa10_tool_tip(q); }

Controller configured(const ntoa::SchemeParams<double>& params, bool with_obstacle = true) {
  Controller c;
  ntoa::ObstacleSet<double, 2> obstacles;
  if (with_obstacle) obstacles.add(ntoa::Obstacle<double>::point(V3(-0.29, -0.06, 0.72)));
  CHECK_TRUE(c.configure(ntoa::pa10_model<double>(), params, obstacles) == ntoa::ConfigStatus::ok);
  return c;
}

ntoa::StepInput<double, 7> hold_at(const Q& q, const V3& target) { return {q, target, V3::Zero(), V3::Zero()}; }

}  // namespace

TEST_GROUP(Scheme){};

// J qd = r_d_dot - kP e - kI s: the null-space escape never disturbs the task (full-rank J).
TEST(Scheme, TaskVelocityIsRealisedExactlyWithEscapeActive) {
  Controller c = configured(ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape));
  const Q q = initial_joints();
  const V3 rd = end_effector(q) + V3(0.01, -0.02, 0.005);
  const ntoa::StepInput<double, 7> in{q, rd, V3(0.1, 0.0, -0.05), V3::Zero()};
  const V3 s(0.001, 0.002, -0.003);
  const auto r = c.evaluate(in, s);
  CHECK_TRUE(r.status == ntoa::StepStatus::ok);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(c.model(), q, pose);
  const V3 expected = in.desired_velocity_mps - 10 * r.error_m - 10 * s;
  CHECK((ntoa::end_effector_jacobian(pose) * r.qd_radps - expected).norm() < 1e-12);
  CHECK(r.min_distance_m < 0.2);  // the point obstacle is near the initial pose
  CHECK(r.escape_points > 0);
  CHECK_TRUE(r.has(ntoa::StepCondition::escape_active));
}

// Closed form: without obstacles and with J of full rank, e'' + kP e' + kI e = 0 with e(0) = e0,
// e'(0) = -kP e0. Run the controller at 10 kHz on a joint integrator and compare with the solution.
TEST(Scheme, NtoaErrorFollowsTheLinearOdeInClosedForm) {
  const double kp = 10, ki = 16;  // kP^2 > 4 kI: real roots -2 and -8
  Controller c = configured(ntoa::SchemeParams<double>::ntoa(kp, ki, 0, kEscape), false);
  Q q = initial_joints();
  const V3 e0(0.004, -0.003, 0.002);
  const V3 target = end_effector(q) - e0;
  const double h = 1e-4;
  const double l1 = -2, l2 = -8;  // roots of l^2 + kP l + kI
  double worst = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * h;
    // A + B = 1, l1 A + l2 B = -kP
    const double b = (-kp - l1) / (l2 - l1), a = 1 - b;
    const V3 analytic = e0 * (a * std::exp(l1 * t) + b * std::exp(l2 * t));
    const auto r = c.step(hold_at(q, target), h);
    CHECK_TRUE(r.status == ntoa::StepStatus::ok);
    worst = std::max(worst, (r.error_m - analytic).norm());
    q += h * r.qd_radps;
  }
  std::printf("\n  closed-form error dynamics: worst |e - e_analytic| = %.2e m (|e0| = %.2e m, h = %.0e s)", worst,
              e0.norm(), h);
  CHECK(worst < 2e-3 * e0.norm());
}

// MVN and Lee & Buss have no feedback: a constant error is never corrected; NTOA corrects it.
TEST(Scheme, OnlyNtoaCorrectsAnOffset) {
  const Q q0 = initial_joints();
  const V3 target = end_effector(q0) + V3(0.002, 0, 0);
  for (const auto& params : {ntoa::SchemeParams<double>::mvn(), ntoa::SchemeParams<double>::lee_buss(1, kEscape),
                             ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape)}) {
    Controller c = configured(params, false);
    Q q = q0;
    for (int k = 0; k < 2000; ++k) q += 1e-3 * c.step(hold_at(q, target), 1e-3).qd_radps;
    const double final_error = (end_effector(q) - target).norm();
    if (params.kind() == ntoa::SchemeKind::ntoa)
      CHECK(final_error < 1e-4);
    else
      DOUBLES_EQUAL(0.002, final_error, 1e-12);
  }
  STRCMP_EQUAL("mvn", ntoa::to_string(ntoa::SchemeParams<double>::mvn().kind()));
  STRCMP_EQUAL("lee-buss", ntoa::to_string(ntoa::SchemeParams<double>::lee_buss(1, kEscape).kind()));
}

TEST(Scheme, BadInputGivesStatusAndZeroCommand) {
  Controller c = configured(ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Q q = initial_joints();
  const V3 rd = end_effector(q);
  c.step(hold_at(q, rd + V3(0.01, 0, 0)), 1e-3);
  const V3 integral_before = c.integral_m_s();
  Q bad_q = q;
  bad_q(3) = nan;
  const ntoa::StepInput<double, 7> inputs[] = {hold_at(bad_q, rd),
                                               hold_at(q, V3(inf, 0, 0)),
                                               {q, rd, V3(0, nan, 0), V3::Zero()},
                                               {q, rd, V3::Zero(), V3(0, 0, inf)}};
  for (const auto& in : inputs) {
    const auto r = c.step(in, 1e-3);
    CHECK_TRUE(r.status == ntoa::StepStatus::invalid_input);
    CHECK_TRUE(r.qd_radps.isZero(0.0));
  }
  for (double dt : {0.0, -1e-3, nan, inf})
    CHECK_TRUE(c.step(hold_at(q, rd), dt).status == ntoa::StepStatus::invalid_input);
  CHECK_TRUE(c.integral_m_s() == integral_before);  // invalid steps leave the state alone
  // A target a kilometre away saturates instead of overflowing.
  const auto far = c.step(hold_at(q, V3(1e3, 0, 0)), 1e-3);
  CHECK_TRUE(far.has(ntoa::StepCondition::velocity_saturated));
  CHECK_TRUE(ntoa::all_finite(far.qd_radps));
  // Astronomically far: the task velocity overflows to Inf; the step refuses instead of commanding it.
  Controller huge_gain = configured(ntoa::SchemeParams<double>::ntoa(1e300, 0, 0, kEscape), false);
  const auto overflow = huge_gain.step(hold_at(q, V3(1e300, 0, 0)), 1e-3);
  CHECK_TRUE(overflow.status == ntoa::StepStatus::invalid_input);
  CHECK_TRUE(overflow.qd_radps.isZero(0.0));
  // Unconfigured controller.
  Controller none;
  CHECK_TRUE(none.step(hold_at(q, rd), 1e-3).status == ntoa::StepStatus::invalid_input);
}

TEST(Scheme, StretchedArmIsRankDeficientAndFinite) {
  Controller c = configured(ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape));
  // Straight up: joints 1, 3, 5, 7 turn about the arm's own axis and joints 2, 4, 6 are parallel, so the
  // tip can move in one horizontal direction only: rank 1.
  const Q stretched = Q::Zero();
  const auto r = c.step(hold_at(stretched, end_effector(stretched) + V3(0.01, 0.01, 0.01)), 1e-3);
  CHECK_TRUE(r.status == ntoa::StepStatus::limited);
  CHECK_TRUE(r.has(ntoa::StepCondition::rank_deficient));
  LONGS_EQUAL(1, r.rank);
  CHECK_TRUE(ntoa::all_finite(r.qd_radps));
  CHECK_FALSE(r.has(ntoa::StepCondition::outside_joint_limits));
}

TEST(Scheme, ObstacleOnTheLinkIsFlaggedAndFinite) {
  const auto model = ntoa::pa10_model<double>();
  const Q q = initial_joints();
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(model, q, pose);
  const auto forearm = ntoa::link_segment_in_world(pose, model.links[2]);
  ntoa::ObstacleSet<double, 2> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point(forearm.a_m + 0.5 * (forearm.b_m - forearm.a_m)));
  Controller c;
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape), obstacles) ==
             ntoa::ConfigStatus::ok);
  const auto r = c.step(hold_at(q, end_effector(q)), 1e-3);
  CHECK_TRUE(r.has(ntoa::StepCondition::contact));
  CHECK_TRUE(r.status == ntoa::StepStatus::unsafe);
  LONGS_EQUAL(2, r.nearest_link);
  DOUBLES_EQUAL(0.0, r.min_distance_m, 1e-12);
  CHECK_TRUE(ntoa::all_finite(r.qd_radps));
}

TEST(Scheme, ZeroLengthLinkIsHandled) {
  auto model = ntoa::pa10_model<double>();
  model.links[0].to_local_m = model.links[0].from_local_m;  // degenerate base segment
  CHECK_TRUE(model.is_valid());
  Controller c;
  ntoa::ObstacleSet<double, 2> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point(V3(0.0, 0.0, 0.0)));  // exactly on the degenerate link
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape), obstacles) ==
             ntoa::ConfigStatus::ok);
  const auto r = c.step(hold_at(initial_joints(), end_effector(initial_joints())), 1e-3);
  CHECK_TRUE(r.status == ntoa::StepStatus::unsafe);
  CHECK_TRUE(r.has(ntoa::StepCondition::contact));
  CHECK_TRUE(ntoa::all_finite(r.qd_radps));
}

TEST(Scheme, SaturationKeepsDirectionAndLimits) {
  Controller c = configured(ntoa::SchemeParams<double>::ntoa(1000, 0, 0, kEscape), false);
  const Q q = initial_joints();
  const auto r = c.step(hold_at(q, end_effector(q) + V3(0.1, 0.1, -0.1)), 1e-3);
  CHECK_TRUE(r.has(ntoa::StepCondition::velocity_saturated));
  CHECK(r.saturation_factor < 1.0);
  const Q limit = c.model().joint_velocity_max_radps;
  CHECK(((r.qd_radps.cwiseAbs() - limit).array() <= 1e-12).all());
  // Uniform scaling: exactly one joint sits at its limit, and the command is parallel to the unsaturated one.
  CHECK(((r.qd_radps.cwiseAbs() - limit).array().abs() < 1e-12).count() >= 1);
  const auto unsaturated = c.evaluate(hold_at(q, end_effector(q) + V3(1e-4, 1e-4, -1e-4)), V3::Zero());
  CHECK_FALSE(unsaturated.has(ntoa::StepCondition::velocity_saturated));
  CHECK(std::abs(unsaturated.qd_radps.normalized().dot(r.qd_radps.normalized()) - 1.0) < 1e-12);
}

TEST(Scheme, FixedPointSaturationNeverExceedsTheLimit) {
  // Found by the step fuzzer: with |qd| near the Q31.32 range the rounded scale factor's error times |qd|
  // left a joint 0.25 rad/s above its limit. Every joint must end within its limit, exactly.
  using F = ntoa::Q32;
  const auto model = ntoa::pa10_model<F>();
  for (int k = 0; k < 200; ++k) {
    ntoa::Vector<F, 7> qd;
    for (int j = 0; j < 7; ++j) qd(j) = F::from_double((j % 2 == 0 ? 1 : -1) * (1e8 + 1.37e7 * k) / (1 + j % 3));
    const F factor = ntoa::saturate_uniformly(qd, model.joint_velocity_max_radps);
    CHECK(factor < F(1));
    for (int j = 0; j < 7; ++j) CHECK(ntoa::math::abs(qd(j)) <= model.joint_velocity_max_radps(j));
  }
}

namespace {
// One step of the scalar type's controller at theta toward `target`, with one point obstacle.
template <typename Scalar>
ntoa::StepResult<double, 7> step_at(const Q& theta, const V3& target, const V3& obstacle) {
  ntoa::NtoaController<ntoa::Pa10Model<Scalar>, 1> c;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point(obstacle).template cast<Scalar>());
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape).template cast<Scalar>();
  CHECK_TRUE(c.configure(ntoa::pa10_model<Scalar>(), params, obstacles) == ntoa::ConfigStatus::ok);
  const auto r =
      c.evaluate({ntoa::scalar_cast<Scalar>(theta), ntoa::scalar_cast<Scalar>(target), ntoa::Vector3<Scalar>::Zero()},
                 ntoa::Vector3<Scalar>::Zero());
  ntoa::StepResult<double, 7> d;
  d.status = r.status;
  d.rank = r.rank;
  d.conditions = r.conditions;
  d.qd_radps = ntoa::scalar_cast<double>(r.qd_radps);
  return d;
}

template <typename Scalar>
void check_bounded(const Q& theta, const V3& target, const V3& obstacle, const char* what) {
  const auto r = step_at<Scalar>(theta, target, obstacle);
  const Q limit = ntoa::pa10_model<double>().joint_velocity_max_radps;
  if (r.status == ntoa::StepStatus::invalid_input || !ntoa::all_finite(r.qd_radps) ||
      !((r.qd_radps.cwiseAbs() - limit).array() <= 1e-9).all()) {
    std::printf("\n  %s: status %s, qd %g", what, ntoa::to_string(r.status), r.qd_radps.cwiseAbs().maxCoeff());
    FAIL("the step is not finite and bounded");
  }
}

template <typename Scalar>
void check_singular_family() {
  const V3 far_obstacle(2.0, 2.0, 2.0);
  const Q stretched = Q::Zero();  // straight up: joints 2, 4, 6 parallel, 1, 3, 5, 7 on the line
  const V3 above = end_effector(stretched) + V3(0.05, 0.02, -0.03);
  const auto at_singularity = step_at<Scalar>(stretched, above, far_obstacle);
  CHECK_TRUE(at_singularity.status == ntoa::StepStatus::limited);
  CHECK_TRUE(at_singularity.has(ntoa::StepCondition::rank_deficient));
  CHECK(at_singularity.rank < 3);
  check_bounded<Scalar>(stretched, above, far_obstacle, "stretched");
  for (const double eps : {1e-2, 1e-4, 1e-6}) {  // near-singular neighbours: bounded by the saturation
    Q near = stretched;
    near(3) = eps;
    check_bounded<Scalar>(near, above, far_obstacle, "near stretched");
  }
  Q wrist = initial_joints();
  wrist(4) = 0;  // wrist aligned: joints 4 and 6 on one line; the position Jacobian keeps full rank
  wrist(5) = 0;
  check_bounded<Scalar>(wrist, end_effector(wrist) + V3(0.01, 0, 0), far_obstacle, "wrist aligned");
  // An obstacle on the path: at the end effector's target, and touching a link (contact).
  const Q q = initial_joints();
  const V3 target = end_effector(q) + V3(0.02, 0.0, 0.0);
  check_bounded<Scalar>(q, target, target, "obstacle at the target");
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), q, pose);
  const V3 on_link = pose.end_effector_m();
  const auto touching = step_at<Scalar>(q, target, on_link);
  CHECK_TRUE(touching.has(ntoa::StepCondition::contact));
  check_bounded<Scalar>(q, target, on_link, "obstacle on a link");
}
}  // namespace

TEST(Scheme, SingularConfigurationsStayBounded) {
  check_singular_family<double>();
  check_singular_family<float>();
  check_singular_family<ntoa::Q32>();
}

TEST(Scheme, ConfigurationIsValidated) {
  Controller c;
  ntoa::ObstacleSet<double, 2> none;
  auto model = ntoa::pa10_model<double>();
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::ntoa(-1, 10, 1, kEscape), none) ==
             ntoa::ConfigStatus::invalid_params);
  CHECK_TRUE(Controller::refused_field(ntoa::SchemeParams<double>::ntoa(-1, 10, 1, kEscape)) == ntoa::ParamsField::kp);
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.05, 0.2, 2.0}), none) ==
             ntoa::ConfigStatus::invalid_params);
  CHECK_TRUE(Controller::refused_field(ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.05, 0.2, 2.0})) ==
             ntoa::ParamsField::escape);
  ntoa::SchemeParams<double> nan_ki = ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape);
  nan_ki.ki_rotation = std::numeric_limits<double>::quiet_NaN();
  STRCMP_EQUAL("ki_rotation (finite, >= 0)", ntoa::to_string(Controller::refused_field(nan_ki)));
  CHECK_TRUE(Controller::refused_field(ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape)) ==
             ntoa::ParamsField::none);
  model.joint_velocity_max_radps(2) = 0;
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::mvn(), none) == ntoa::ConfigStatus::invalid_model);
  CHECK_FALSE(c.configured());
  model = ntoa::pa10_model<double>();
  model.dh[4].d_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_TRUE(c.configure(model, ntoa::SchemeParams<double>::mvn(), none) == ntoa::ConfigStatus::invalid_model);
  STRCMP_EQUAL("invalid_model", ntoa::to_string(ntoa::ConfigStatus::invalid_model));
}

TEST(Scheme, FloatControllerTracksLikeDouble) {
  ntoa::NtoaController<ntoa::Pa10Model<float>, 2> cf;
  ntoa::ObstacleSet<float, 2> obstacles;
  obstacles.add(ntoa::Obstacle<float>::point({-0.29f, -0.06f, 0.72f}));
  CHECK_TRUE(cf.configure(ntoa::pa10_model<float>(), ntoa::SchemeParams<float>::ntoa(10, 10, 1, {0.2f, 0.05f, 2.0f}),
                          obstacles) == ntoa::ConfigStatus::ok);
  Controller cd = configured(ntoa::SchemeParams<double>::ntoa(10, 10, 1, kEscape));
  const Q q = initial_joints();
  const V3 rd = end_effector(q) + V3(0.01, 0, 0);
  const auto rdbl = cd.evaluate(hold_at(q, rd), V3::Zero());
  const auto rflt =
      cf.evaluate({q.cast<float>(), rd.cast<float>(), ntoa::Vector3<float>::Zero(), ntoa::Vector3<float>::Zero()},
                  ntoa::Vector3<float>::Zero());
  CHECK((rdbl.qd_radps - rflt.qd_radps.cast<double>()).norm() < 1e-4 * rdbl.qd_radps.norm() + 1e-5);
}
