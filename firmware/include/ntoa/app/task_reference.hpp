// SPDX-License-Identifier: Apache-2.0
// ntoa/app/task_reference.hpp - what the control loop is told to track in one cycle: the desired tool
// position r_d and velocity r_d_dot of eq. (6), and for a pose task (m = 6) the desired orientation q_d and
// angular velocity omega_d (orientation_error.hpp). The realisation error delta of eq. (7) is not part of
// it: on a bus it is what the plant does, not what the controller is told.
#pragma once

#include "ntoa/control/step_result.hpp"
#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa::app {

template <typename Scalar, int TaskDim>
struct OrientationSetpoint {
  static_assert(TaskDim == kPositionTask, "a task is the position (3) or the pose (6)");
};
// q_d starts as the zero quaternion, which the controller refuses (FAULT, scheme_invalid): a pose loop
// never holds an orientation nobody gave it.
template <typename Scalar>
struct OrientationSetpoint<Scalar, kPoseTask> {
  UnitQuaternion<Scalar> desired{Scalar(0), Scalar(0), Scalar(0), Scalar(0)};  // q_d, the tool frame in the world
  Vector3<Scalar> angular_velocity_radps = Vector3<Scalar>::Zero();            // omega_d, in the world
};

template <typename Scalar, int TaskDim = kPositionTask>
struct TaskReference {
  Vector3<Scalar> position_m = Vector3<Scalar>::Zero();    // r_d
  Vector3<Scalar> velocity_mps = Vector3<Scalar>::Zero();  // r_d_dot
  OrientationSetpoint<Scalar, TaskDim> orientation{};      // empty for the position task
};

// The step's input for `reference` (theta and the realisation error are the caller's).
template <typename Scalar, int Joints, int TaskDim>
void set_reference(StepInput<Scalar, Joints, TaskDim>& in, const TaskReference<Scalar, TaskDim>& reference) {
  in.desired_position_m = reference.position_m;
  in.desired_velocity_mps = reference.velocity_mps;
  if constexpr (TaskDim == kPoseTask) {
    in.orientation.desired = reference.orientation.desired;
    in.orientation.desired_angular_velocity_radps = reference.orientation.angular_velocity_radps;
  }
}

}  // namespace ntoa::app
