// SPDX-License-Identifier: Apache-2.0
// The control loop's step: obstacles replaced between cycles keep the scheme's state, and one on a link makes the
// step unsafe and stops the arm; a pose loop commands what the pose controller does for the reference it is given.
#include "loop_rig.hpp"

using namespace ntoa::test::loop_rig;

TEST_GROUP(LoopControllerStep){};

// Obstacles change between cycles without a reconfiguration; one that lands on a link makes the step unsafe
// (contact): the loop goes to SAFE_STOP with step_unsafe, says so once by EMCY and commands zero from then on.
TEST(LoopControllerStep, AnObstacleUpdatedOntoALinkStopsTheArm) {
  Rig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ObstacleSet<double, 1> far;
  far.add(ntoa::Obstacle<double>::sphere({1.5, 1.5, 1.5}, 0.1));
  CHECK_TRUE(r.loop.set_obstacles(far) == ntoa::ConfigStatus::ok);
  CHECK_FALSE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  const ntoa::Vector3<double> integral = r.loop.controller().integral_m_s();
  CHECK(integral.norm() > 0);
  // Refusals change nothing: an obstacle with a negative radius, a model with a NaN, while OPERATIONAL.
  auto broken = ntoa::Obstacle<double>::sphere({0, 0, 1}, 0.1);
  broken.radius_m = -1;
  CHECK_TRUE(r.loop.set_obstacle(0, broken) == ntoa::ConfigStatus::invalid_obstacle);
  auto bad_model = ntoa::pa10_model<double>();
  bad_model.dh[2].a_m = std::nan("");
  CHECK_TRUE(r.loop.configure(bad_model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}), far, {}) ==
             ntoa::ConfigStatus::invalid_model);
  CHECK_TRUE(r.loop.controller().integral_m_s() == integral);
  CHECK_FALSE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), r.theta, pose);
  const auto forearm = ntoa::link_segment_in_world(pose, ntoa::pa10_model<double>().links[2]);
  ntoa::ObstacleSet<double, 1> on_link;
  on_link.add(ntoa::Obstacle<double>::sphere(0.5 * (forearm.a_m + forearm.b_m), 0.05));
  CHECK_TRUE(r.loop.set_obstacles(on_link) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::step_unsafe);
  CHECK_TRUE(r.loop.last_result().has(ntoa::StepCondition::contact));
  const auto* emcy = r.find(proto::kEmergencyBase + proto::kControllerNode);
  CHECK_TRUE(emcy != nullptr);
  LONGS_EQUAL(static_cast<int>(ntoa::app::FaultReason::step_unsafe), emcy->data[3]);
  CHECK_TRUE(all_zero(r.step()));
}

// A pose loop tracks the whole reference it is given: the command is the pose controller's for the same
// joints, q_d and omega_d (omega_d changes it); a reference that names no orientation is refused (FAULT).
TEST(LoopControllerStep, APoseLoopTracksTheOrientationItIsGivenAndRefusesNone) {
  RigOf<ntoa::kPoseTask> r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::fault);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::scheme_invalid);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), r.theta, pose);
  r.reference.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
  r.reference.orientation.angular_velocity_radps = ntoa::Vector3<double>(0, 0, 0.2);
  r.loop.reset();
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPoseTask> alone;
  CHECK_TRUE(alone.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                             {}) == ntoa::ConfigStatus::ok);
  ntoa::StepInput<double, 7, ntoa::kPoseTask> in{r.theta, ntoa::Vector3<double>::Zero(), ntoa::Vector3<double>::Zero()};
  ntoa::app::set_reference(in, r.reference);
  const auto with_omega = alone.evaluate(in, ntoa::Vector<double, 6>::Zero());
  in.orientation.desired_angular_velocity_radps.setZero();
  const auto without = alone.evaluate(in, ntoa::Vector<double, 6>::Zero());
  // The joints reach the loop as 2^-32 rad steps: the commands agree to that resolution.
  CHECK((r.loop.last_command() - with_omega.qd_radps).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((with_omega.qd_radps - without.qd_radps).cwiseAbs().maxCoeff() > 0.05);
}
