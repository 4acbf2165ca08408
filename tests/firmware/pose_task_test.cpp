// SPDX-License-Identifier: Apache-2.0
// The pose task (m = 6): the orientation error against Eigen's quaternions and angle-axis, the 6 x n
// command against KDL's ChainIkSolverVel_pinv, decay of position and orientation errors at their own gains
// in double, float and Q31.32, the escape confined to the one-dimensional null space of a 7-joint arm,
// and the refusals (an escape without a null space, a quaternion that is not of unit length).
#include <kdl/chainiksolvervel_pinv.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>

#include "kdl_peer.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/robots/ur5e.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using PandaPose = ntoa::NtoaController<ntoa::PandaModel<double>, 1, ntoa::kPoseTask>;

const ntoa::Vector<double, 7> kPandaStart =
    (ntoa::Vector<double, 7>() << 0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.8).finished();

ntoa::UnitQuaternion<double> quaternion_from_eigen(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Eigen::Matrix3d random_rotation(ntoa::test::Random& rng) {
  const Eigen::Vector3d axis = rng.uniform_matrix<3, 1>().normalized();
  return Eigen::AngleAxisd(rng.uniform(0, M_PI), axis).toRotationMatrix();
}

ntoa::ChainPose<double, 7> panda_pose_at(const ntoa::Vector<double, 7>& q) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::panda_model<double>(), q, pose);
  return pose;
}

}  // namespace

TEST_GROUP(PoseTask){};

TEST(PoseTask, QuaternionsAndOrientationErrorsMatchEigen) {
  ntoa::test::Random rng(181);
  double worst_quaternion = 0, worst_error = 0;
  for (int n = 0; n < 2000; ++n) {
    // Every branch of Shepperd's method: angles up to pi about random axes (trace down to -1).
    const Eigen::Matrix3d r = random_rotation(rng);
    const ntoa::UnitQuaternion<double> q = ntoa::quaternion_of<double>(r);
    Eigen::Quaterniond expected(r);
    const double sign = (expected.w() * q.w + expected.vec().dot(q.vec())) < 0 ? -1 : 1;  // q and -q: one rotation
    worst_quaternion =
        std::max(worst_quaternion, std::abs(sign * expected.w() - q.w) + (sign * expected.vec() - q.vec()).norm());

    const Eigen::Matrix3d desired = random_rotation(rng);
    const ntoa::Vector3<double> e =
        ntoa::orientation_error<double>(r, quaternion_from_eigen(Eigen::Quaterniond(desired)));
    const Eigen::AngleAxisd relative(r * desired.transpose());  // desired -> current, in the world
    const Eigen::Vector3d reference = 2 * std::sin(relative.angle() / 2) * relative.axis();
    worst_error = std::max(worst_error, (e - reference).norm());
  }
  std::printf("\n  2000 rotations: quaternion vs Eigen %.1e, orientation error vs 2 sin(angle/2) axis %.1e",
              worst_quaternion, worst_error);
  CHECK(worst_quaternion < 1e-14);
  CHECK(worst_error < 1e-14);
}

TEST(PoseTask, CommandMatchesKdlPseudoinverseSolver) {
  const auto model = ntoa::panda_model<double>();
  const KDL::Chain chain = ntoa::test::kdl_chain(model);
  KDL::ChainIkSolverVel_pinv kdl_solver(chain, 1e-12, 300);
  ntoa::test::Random rng(182);
  PandaPose c;
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(c.configure(model, {}, {})));
  double worst = 0;
  int compared = 0;
  for (int n = 0; n < 200; ++n) {
    const ntoa::Vector<double, 7> q = rng.joints_within(model);
    const auto pose = panda_pose_at(q);
    PandaPose::Input in{q, pose.end_effector_m(), 0.05 * rng.uniform_matrix<3, 1>()};  // slow enough not to saturate
    in.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
    in.orientation.desired_angular_velocity_radps = 0.05 * rng.uniform_matrix<3, 1>();
    const auto r = c.evaluate(in, PandaPose::TaskVector::Zero());
    if (r.rank < 6 || r.has(ntoa::StepCondition::velocity_saturated)) continue;  // near a singularity
    ++compared;
    KDL::JntArray qdot(7);
    const KDL::Twist twist(
        KDL::Vector(in.desired_velocity_mps.x(), in.desired_velocity_mps.y(), in.desired_velocity_mps.z()),
        KDL::Vector(in.orientation.desired_angular_velocity_radps.x(),
                    in.orientation.desired_angular_velocity_radps.y(),
                    in.orientation.desired_angular_velocity_radps.z()));
    CHECK(kdl_solver.CartToJnt(ntoa::test::to_kdl(q), twist, qdot) >= 0);
    double e = 0;
    for (int i = 0; i < 7; ++i) e = std::max(e, std::abs(r.qd_radps(i) - qdot(static_cast<unsigned>(i))));
    worst = std::max(worst, e);
  }
  std::printf("\n  Panda pose task, %d of 200 configurations: J^+ v vs KDL ChainIkSolverVel_pinv %.1e rad/s", compared,
              worst);
  CHECK(compared > 150);
  CHECK(worst < 1e-12);
}

namespace {

// From a start 3 cm and 0.1 rad off, position and orientation errors decay at their own gains:
// (1 - h kP)^N and (1 - h kP_rot)^N; returns the worse ratio of measured to predicted.
template <typename Scalar>
double worst_decay_ratio() {
  using Controller = ntoa::NtoaController<ntoa::PandaModel<Scalar>, 1, ntoa::kPoseTask>;
  Controller c;
  ntoa::SchemeParams<Scalar> params{};
  params.kp = ntoa::lit<Scalar>(10);
  params.kp_rotation = ntoa::lit<Scalar>(20);
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok),
              static_cast<int>(c.configure(ntoa::panda_model<Scalar>(), params, {})));
  const auto pose = panda_pose_at(kPandaStart);
  const Eigen::Matrix3d desired =
      Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, -1).normalized()) * pose.end_effector_rotation();
  typename Controller::Input in{ntoa::scalar_cast<Scalar>(kPandaStart),
                                ntoa::scalar_cast<Scalar>(ntoa::Vector3<double>(
                                    pose.end_effector_m() + ntoa::Vector3<double>(0.03, -0.02, 0.01))),
                                ntoa::Vector3<Scalar>::Zero()};
  const auto qd = quaternion_from_eigen(Eigen::Quaterniond(desired));
  in.orientation.desired = {ntoa::lit<Scalar>(qd.w), ntoa::lit<Scalar>(qd.x), ntoa::lit<Scalar>(qd.y),
                            ntoa::lit<Scalar>(qd.z)};
  const Scalar dt = ntoa::lit<Scalar>(0.001);
  constexpr int kSteps = 200;
  double first_p = 0, first_o = 0, last_p = 0, last_o = 0;
  for (int k = 0; k < kSteps; ++k) {
    const auto r = c.step(in, dt);
    CHECK_TRUE(r.status == ntoa::StepStatus::ok);
    last_p = ntoa::scalar_cast<double>(r.error_m).norm();
    last_o = ntoa::scalar_cast<double>(r.orientation_error_rad).norm();
    if (k == 0) first_p = last_p, first_o = last_o;
    in.theta_rad += dt * r.qd_radps;
  }
  const double p = last_p / (first_p * std::pow(1 - 0.001 * 10, kSteps - 1));
  const double o = last_o / (first_o * std::pow(1 - 0.001 * 20, kSteps - 1));
  return std::max(std::abs(p - 1), std::abs(o - 1));
}

}  // namespace

TEST(PoseTask, PositionAndOrientationDecayAtTheirOwnGains) {
  const double d = worst_decay_ratio<double>(), f = worst_decay_ratio<float>(), x = worst_decay_ratio<ntoa::Q32>();
  std::printf(
      "\n  Panda pose task, 200 steps: decay vs (1 - h kP)^N, worst deviation double %.2e, float %.2e, Q31.32 %.2e", d,
      f, x);
  CHECK(d < 5e-3);
  CHECK(f < 5e-3);
  CHECK(x < 5e-3);
}

TEST(PoseTask, EscapeStaysInTheOneDimensionalNullSpace) {
  const auto model = ntoa::panda_model<double>();
  const auto pose = panda_pose_at(kPandaStart);
  ntoa::ObstacleSet<double, 1> obstacles;  // 6 cm from the elbow (frame 4's origin)
  CHECK_TRUE(
      obstacles.add(ntoa::Obstacle<double>::point(pose.frame_origin_m(4) + ntoa::Vector3<double>(0.0, 0.06, 0.0))));
  PandaPose avoiding, tracking;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 0, 1, {0.2, 0.05, 2.0});
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(avoiding.configure(model, params, obstacles)));
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(tracking.configure(model, {}, {})));
  PandaPose::Input in{kPandaStart, pose.end_effector_m(), ntoa::Vector3<double>(0.05, 0, 0)};
  in.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
  in.orientation.desired_angular_velocity_radps = ntoa::Vector3<double>(0, 0, 0.1);
  const auto r = avoiding.evaluate(in, PandaPose::TaskVector::Zero());
  const auto plain = tracking.evaluate(in, PandaPose::TaskVector::Zero());
  CHECK_TRUE(r.has(ntoa::StepCondition::escape_active));
  CHECK_FALSE(r.has(ntoa::StepCondition::velocity_saturated));
  const ntoa::Vector<double, 7> escape = r.qd_radps - plain.qd_radps;
  ntoa::Matrix<double, 6, 7> j;
  ntoa::end_effector_geometric_jacobian(pose, j);
  std::printf("\n  Panda pose task with an obstacle at the elbow: |escape| %.3f rad/s, |J escape| %.1e", escape.norm(),
              (j * escape).norm());
  CHECK(escape.norm() > 1e-2);
  CHECK((j * escape).norm() < 1e-12);
}

TEST(PoseTask, RefusesAnEscapeWithoutNullSpaceAndQuaternionsOfWrongLength) {
  ntoa::NtoaController<ntoa::Ur5eModel<double>, 1, ntoa::kPoseTask> ur5e;
  const auto escape = ntoa::SchemeParams<double>::ntoa(10, 0, 1, {0.2, 0.05, 2.0});
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::invalid_params),
              static_cast<int>(ur5e.configure(ntoa::ur5e_model<double>(), escape, {})));
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok),
              static_cast<int>(ur5e.configure(ntoa::ur5e_model<double>(), ntoa::SchemeParams<double>{}, {})));

  PandaPose c;
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok),
              static_cast<int>(c.configure(ntoa::panda_model<double>(), escape, {})));
  const auto pose = panda_pose_at(kPandaStart);
  PandaPose::Input in{kPandaStart, pose.end_effector_m(), ntoa::Vector3<double>::Zero()};
  in.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
  CHECK_TRUE(c.evaluate(in, PandaPose::TaskVector::Zero()).status == ntoa::StepStatus::ok);
  auto& q = in.orientation.desired;
  q = {1.01 * q.w, 1.01 * q.x, 1.01 * q.y, 1.01 * q.z};  // |q|^2 = 1.0201: not a rotation
  CHECK_TRUE(c.evaluate(in, PandaPose::TaskVector::Zero()).status == ntoa::StepStatus::invalid_input);
  in.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
  in.orientation.desired_angular_velocity_radps.y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_TRUE(c.evaluate(in, PandaPose::TaskVector::Zero()).status == ntoa::StepStatus::invalid_input);
}
