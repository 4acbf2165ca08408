// SPDX-License-Identifier: Apache-2.0
// The joint-limit term (joint_limits.hpp): a joint driven at full speed towards its limit comes to rest at
// it within its acceleration limit and never passes it; near a limit the command stays within the bounds
// while the task velocity is kept (J qd = v_task) wherever the other joints can carry it, and the result
// says when they cannot; the term is off unless asked for.
#include <cmath>
#include <cstdio>

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

TEST_GROUP(JointLimits){};

namespace {

// One joint commanded at its velocity limit towards its upper limit from 0.5 rad away, bounded by the
// term at period h: returns the overshoot (> 0: past the limit), the largest deceleration and where it
// rests after 2 s.
template <typename Scalar>
void brake_run(double& overshoot, double& worst_deceleration, double& rest_distance) {
  auto model = ntoa::iiwa14_model<Scalar>();
  const double h = 1e-3;
  ntoa::Vector<Scalar, 7> q = ntoa::Vector<Scalar, 7>::Zero();
  q(3) = model.joint_max_rad(3) - ntoa::lit<Scalar>(0.5);
  double previous = ntoa::to_double(model.joint_velocity_max_radps(3));
  overshoot = -1e9;
  worst_deceleration = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto b = ntoa::joint_velocity_bounds(model, q, ntoa::lit<Scalar>(h));
    const Scalar v = std::min(model.joint_velocity_max_radps(3), b.upper_radps(3));
    worst_deceleration = std::max(worst_deceleration, (previous - ntoa::to_double(v)) / h);
    previous = ntoa::to_double(v);
    q(3) += ntoa::lit<Scalar>(h) * v;
    overshoot = std::max(
        overshoot, ntoa::to_double(q(3) - (model.joint_max_rad(3) - ntoa::lit<Scalar>(ntoa::kJointLimitGuard_rad))));
  }
  rest_distance = ntoa::to_double(model.joint_max_rad(3) - ntoa::lit<Scalar>(ntoa::kJointLimitGuard_rad) - q(3));
}

}  // namespace

TEST(JointLimits, AJointComesToRestAtItsLimitWithinItsAcceleration) {
  const double a = ntoa::iiwa14_model<double>().joint_acceleration_max_radps2(3);
  for (int scalar = 0; scalar < 3; ++scalar) {
    double overshoot = 0, deceleration = 0, rest = 0;
    if (scalar == 0) brake_run<double>(overshoot, deceleration, rest);
    if (scalar == 1) brake_run<float>(overshoot, deceleration, rest);
    if (scalar == 2) brake_run<ntoa::Q32>(overshoot, deceleration, rest);
    std::printf(
        "\n  joint 4 braking to its limit (%s): past the guard 1e-5 rad inside it %.1e rad, deceleration %.3f of %.1f "
        "rad/s^2, rests %.1e rad short of the guard",
        scalar == 0   ? "double"
        : scalar == 1 ? "float"
                      : "Q31.32",
        overshoot, deceleration, a, rest);
    CHECK(overshoot <= 0);
    // The exact discrete braking law, up to rounding; in float the distance to the limit is known to one
    // ulp of q (2.4e-7 rad near 2.09 rad), and a velocity from it to ulp / h: up to 2 ulp / h^2 more.
    const double resolution = scalar == 1 ? 2.0 * static_cast<double>(std::nextafter(2.1f, 3.0f) - 2.1f) : 0.0;
    CHECK(deceleration <= a * (1 + 1e-3) + resolution / (1e-3 * 1e-3));
    CHECK(rest < 1e-3);
  }
}

namespace {

using Iiwa = ntoa::NtoaController<ntoa::Iiwa14Model<double>, 1>;
using PandaPose = ntoa::NtoaController<ntoa::PandaModel<double>, 1, ntoa::kPoseTask>;

struct NearLimitFigures {
  int runs = 0, limited = 0, violated = 0, escaping = 0;
  double worst_bound_excess = 0, worst_task_error = 0;
};

// Random configurations with one joint (a position task) or two (a pose task) 1e-4 to 0.02 rad from a
// limit, a task velocity up to 0.3 m/s (and rad/s) and a point obstacle 8 cm from the elbow (the escape
// acts): every command within the bounds; where the task is not reported violated, J qd = v_task.
template <typename Controller>
NearLimitFigures near_limit_figures(const typename Controller::Model& model, std::uint64_t seed) {
  constexpr int kTask = Controller::kTaskDim;
  ntoa::test::Random rng(seed);
  NearLimitFigures f;
  Controller c;
  auto params = ntoa::SchemeParams<double>::ntoa(0, 0, 0.2, {0.2, 0.05, 2.0});
  params.keep_joint_limits = true;
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(c.configure(model, params, {})));
  for (int n = 0; n < 500; ++n) {
    ntoa::Vector<double, 7> q = rng.joints_within(model);
    for (int k = 0; k < (kTask == ntoa::kPoseTask ? 2 : 1); ++k) {
      const int j = static_cast<int>(rng.uniform(0, 6.999));
      const double gap = rng.uniform(1e-4, 0.02);
      q(j) = rng.uniform(0, 1) < 0.5 ? model.joint_min_rad(j) + gap : model.joint_max_rad(j) - gap;
    }
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, q, pose);
    ntoa::ObstacleSet<double, 1> obstacle;
    CHECK_TRUE(obstacle.add(
        ntoa::Obstacle<double>::point(pose.frame_origin_m(4) + 0.08 * rng.uniform_matrix<3, 1>().normalized())));
    CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(c.set_obstacles(obstacle)));
    typename Controller::Input in{q, pose.end_effector_m(), 0.3 * rng.uniform_matrix<3, 1>()};
    ntoa::Vector<double, kTask> v;
    v.template head<3>() = in.desired_velocity_mps;
    if constexpr (kTask == ntoa::kPoseTask) {
      in.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
      in.orientation.desired_angular_velocity_radps = 0.3 * rng.uniform_matrix<3, 1>();
      v.template tail<3>() = in.orientation.desired_angular_velocity_radps;
    }
    const auto r = c.evaluate(in, ntoa::Vector<double, kTask>::Zero());
    if (r.has(ntoa::StepCondition::velocity_saturated) || r.rank < kTask)
      continue;  // uniform scaling changes J qd by design
    ++f.runs;
    const auto b = ntoa::joint_velocity_bounds(model, q, 0.0);
    for (int i = 0; i < 7; ++i) {
      f.worst_bound_excess =
          std::max({f.worst_bound_excess, r.qd_radps(i) - b.upper_radps(i), b.lower_radps(i) - r.qd_radps(i)});
    }
    f.limited += r.has(ntoa::StepCondition::joint_limits_active) ? 1 : 0;
    f.escaping += r.has(ntoa::StepCondition::escape_active) && r.has(ntoa::StepCondition::joint_limits_active) ? 1 : 0;
    if (r.has(ntoa::StepCondition::task_violated)) {
      ++f.violated;
      continue;
    }
    ntoa::Matrix<double, 6, 7> j;
    ntoa::end_effector_geometric_jacobian(pose, j);
    f.worst_task_error = std::max(f.worst_task_error, (j.topRows<kTask>() * r.qd_radps - v).norm());
  }
  return f;
}

}  // namespace

TEST(JointLimits, CommandsStayWithinTheBoundsAndKeepTheTask) {
  const NearLimitFigures p = near_limit_figures<Iiwa>(ntoa::iiwa14_model<double>(), 191);
  const NearLimitFigures o = near_limit_figures<PandaPose>(ntoa::panda_model<double>(), 192);
  for (const auto* f : {&p, &o}) {
    std::printf(
        "\n  %s near a limit, %d runs: term active in %d (%d of them escaping), task violated in %d; worst bound "
        "excess %.1e rad/s, |J qd - v| %.1e",
        f == &p ? "iiwa position task" : "Panda pose task", f->runs, f->limited, f->escaping, f->violated,
        f->worst_bound_excess, f->worst_task_error);
    CHECK(f->runs > 300);
    CHECK(f->limited > 50);   // the scenes do push joints into their limits
    CHECK(f->escaping > 20);  // with the escape acting beside the term
    CHECK(f->worst_bound_excess <= 1e-12);
    CHECK(f->worst_task_error < 1e-12);
  }
  CHECK(p.violated < p.limited / 10);  // a 3-D task on 7 joints: nearly always kept
  CHECK(o.violated > 0);               // a 6-D task has one spare joint: two held joints break it, and it is said
}

TEST(JointLimits, AControllerWithoutTheTermRefusesToUseIt) {
  ntoa::NtoaController<ntoa::Iiwa14Model<double>, 1, ntoa::kPositionTask, ntoa::controller_feature::kPaperScheme> paper;
  auto params = ntoa::SchemeParams<double>{};
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok),
              static_cast<int>(paper.configure(ntoa::iiwa14_model<double>(), params, {})));
  params.keep_joint_limits = true;
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::invalid_params),
              static_cast<int>(paper.configure(ntoa::iiwa14_model<double>(), params, {})));
}

TEST(JointLimits, TheTermIsOffUnlessAskedFor) {
  const auto model = ntoa::iiwa14_model<double>();
  ntoa::Vector<double, 7> q = ntoa::Vector<double, 7>::Zero();
  q(1) = model.joint_max_rad(1) - 1e-4;
  q(3) = -1.0;
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(model, q, pose);
  ntoa::Matrix<double, 3, 7> j;
  ntoa::end_effector_jacobian(pose, j);
  // A task velocity that joint 2 alone would carry, pushing it past its limit.
  const Iiwa::Input in{q, pose.end_effector_m(), 0.2 * j.col(1).normalized()};
  Iiwa off, on;
  auto params = ntoa::SchemeParams<double>{};
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(off.configure(model, params, {})));
  params.keep_joint_limits = true;
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(on.configure(model, params, {})));
  const auto free_run = off.evaluate(in, ntoa::Vector3<double>::Zero());
  const auto kept = on.evaluate(in, ntoa::Vector3<double>::Zero());
  CHECK(free_run.qd_radps(1) > ntoa::joint_velocity_bounds(model, q, 0.0).upper_radps(1));
  CHECK_FALSE(free_run.has(ntoa::StepCondition::joint_limits_active));
  CHECK_TRUE(kept.has(ntoa::StepCondition::joint_limits_active));
  CHECK(kept.qd_radps(1) <= ntoa::joint_velocity_bounds(model, q, 0.0).upper_radps(1));
}
