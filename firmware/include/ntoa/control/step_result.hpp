// SPDX-License-Identifier: Apache-2.0
// ntoa/control/step_result.hpp - what one control step of eq. (6)-(7) takes and gives: the input (theta,
// r_d, r_d_dot, the realisation error delta of eq. 7) and one verdict on the command, a StepStatus the
// caller acts on plus the set of conditions that led to it (docs/design.md, "Integrating ntoa").
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa {

// The verdict, in rising severity; what a caller does with each:
//   ok             send the command.
//   limited        send it: a usable command that does not realise all of the scheme (the conditions say
//                  which: velocity_saturated, rank_deficient, svd_capped, outside_joint_limits,
//                  task_violated, clearance_rows_dropped).
//   unsafe         do not rely on it: a premise of the scheme failed (contact: a link's surface touches or
//                  overlaps an obstacle's, the clearance the escape keeps is gone; arithmetic_saturated:
//                  the fixed-point type clamped a value; clearance_infeasible: the damper mode found no
//                  command that keeps the safety distance and commands the least-violating one;
//                  clearance_unsolved: its solver reached its iteration cap, or H was not positive
//                  definite). ControlLoop goes to SAFE_STOP.
//   invalid_input  the command is zero (non-finite input, bad period, unconfigured controller, overflow).
enum class StepStatus : std::uint8_t { ok, limited, unsafe, invalid_input, count };

inline constexpr EnumNames<StepStatus> kStepStatusNames{{"ok", "limited", "unsafe", "invalid_input"}};
static_assert(names_complete(kStepStatusNames), "every StepStatus has a name");
constexpr const char* to_string(StepStatus s) { return enum_name(s, kStepStatusNames); }

enum class StepCondition : std::uint8_t {
  rank_deficient,          // rank(J) < m: the truncated J^+ leaves the missing task direction uncontrolled
  svd_capped,              // the SVD hit its sweep cap; the command is computed from the unconverged factors
  velocity_saturated,      // the command was scaled down to the joint velocity limits (saturation_factor < 1);
                           // in the damper mode, its QP held a joint at its velocity limit
  outside_joint_limits,    // theta is outside the model's position limits
  escape_active,           // the escape velocity acts (escape_points > 0)
  contact,                 // a link touches or penetrates an obstacle (d_m at or below the contact distance)
  arithmetic_saturated,    // the scalar type clamped a result in this step (Q-format overflow; never in float)
  joint_limits_active,     // the joint-limit term held a joint at its velocity bound (joint_limits.hpp); in the
                           // damper mode, its QP held one at the term's braking bound
  task_violated,           // the joint-limit term could not keep the task velocity: J qd != v_task
  clearance_active,        // the damper mode: a damper row holds with equality (the constraint shapes the command)
  clearance_infeasible,    // the damper mode: no command keeps every damper row within the velocity bounds;
                           // the least-violating command was given
  clearance_unsolved,      // the damper mode's solver reached its iteration cap: the command (its last
                           // iterate within the bounds) is not verified to keep the rows (a non-finite
                           // factor of H: the stop)
  clearance_rows_dropped,  // the damper mode: more distance branches inside the influence distance than
                           // rows; the farthest got none
  count
};

inline constexpr EnumNames<StepCondition> kStepConditionNames{
    {"rank_deficient", "svd_capped", "velocity_saturated", "outside_joint_limits", "escape_active", "contact",
     "arithmetic_saturated", "joint_limits_active", "task_violated", "clearance_active", "clearance_infeasible",
     "clearance_unsolved", "clearance_rows_dropped"}};
static_assert(names_complete(kStepConditionNames), "every StepCondition has a name");
constexpr const char* to_string(StepCondition c) { return enum_name(c, kStepConditionNames); }

// A set of StepConditions in 16 bits (bit i = condition i).
class StepConditions {
 public:
  constexpr void set(StepCondition c) { bits_ = static_cast<std::uint16_t>(bits_ | bit(c)); }
  constexpr bool has(StepCondition c) const { return (bits_ & bit(c)) != 0; }
  constexpr bool none() const { return bits_ == 0; }
  constexpr std::uint16_t bits() const { return bits_; }

 private:
  static constexpr std::uint16_t bit(StepCondition c) {
    return static_cast<std::uint16_t>(1u << static_cast<unsigned>(c));
  }
  std::uint16_t bits_ = 0;
};

// The status the conditions call for (the table above).
constexpr StepStatus status_of(StepConditions c) {
  if (c.has(StepCondition::contact) || c.has(StepCondition::arithmetic_saturated) ||
      c.has(StepCondition::clearance_infeasible) || c.has(StepCondition::clearance_unsolved)) {
    return StepStatus::unsafe;
  }
  if (c.has(StepCondition::rank_deficient) || c.has(StepCondition::svd_capped) ||
      c.has(StepCondition::velocity_saturated) || c.has(StepCondition::outside_joint_limits) ||
      c.has(StepCondition::task_violated) || c.has(StepCondition::clearance_rows_dropped)) {
    return StepStatus::limited;
  }
  return StepStatus::ok;
}

// The task dimension m: the tool's position (3, the paper's task) or its full pose (6: position and
// orientation). A pose task's reference and report carry the orientation; a position task's carry nothing
// more (empty members).
inline constexpr int kPositionTask = 3;
inline constexpr int kPoseTask = 6;

template <typename Scalar, int TaskDim>
struct OrientationReference {
  static_assert(TaskDim == kPositionTask, "a task is the position (3) or the pose (6)");
};
template <typename Scalar>
struct OrientationReference<Scalar, kPoseTask> {
  UnitQuaternion<Scalar> desired{};                                          // q_d, the tool frame in the world
  Vector3<Scalar> desired_angular_velocity_radps = Vector3<Scalar>::Zero();  // omega_d, in the world
  Vector3<Scalar> realisation_error_radps = Vector3<Scalar>::Zero();         // the rotational part of delta(t)
};

template <typename Scalar, int TaskDim>
struct OrientationReport {};
template <typename Scalar>
struct OrientationReport<Scalar, kPoseTask> {
  Vector3<Scalar> orientation_error_rad = Vector3<Scalar>::Zero();  // e_o (orientation_error.hpp)
};

template <typename Scalar, int Joints, int TaskDim = kPositionTask>
struct StepInput {
  Vector<Scalar, Joints> theta_rad;
  Vector3<Scalar> desired_position_m;                               // r_d
  Vector3<Scalar> desired_velocity_mps;                             // r_d_dot
  Vector3<Scalar> realisation_error_mps = Vector3<Scalar>::Zero();  // delta(t) of eq. (7)
  OrientationReference<Scalar, TaskDim> orientation{};
};

// A base, not a member: a position task's result carries no empty member (no byte of RAM in a loop).
template <typename Scalar, int Joints, int TaskDim = kPositionTask>
struct StepResult : OrientationReport<Scalar, TaskDim> {
  StepStatus status = StepStatus::invalid_input;
  StepConditions conditions{};
  // The damper mode: critical points inside d_i' that got a damper row (here, in the padding before qd: no
  // RAM). The least-violating command's shortfall is the controller's last_clearance_violation_mps().
  int clearance_rows = 0;
  Vector<Scalar, Joints> qd_radps = Vector<Scalar, Joints>::Zero();  // the command, after saturation
  Vector3<Scalar> error_m = Vector3<Scalar>::Zero();                 // e = f(theta) - r_d
  // d_m: smallest link-obstacle surface distance (negative inside an obstacle; without an obstacle
  // +infinity, the largest value in fixed point: has_obstacle() tells).
  Scalar min_distance_m{};
  int nearest_link = -1;                 // the link d_m is measured from; -1 without an obstacle
  int escape_points = 0;                 // critical points inside d1 that contribute to the escape velocity
  Scalar saturation_factor = Scalar(1);  // the uniform scale of the velocity limits (1: none)
  int rank = 0;                          // rank of J found by the SVD
  int svd_sweeps = 0;

  bool has(StepCondition c) const { return conditions.has(c); }
  bool has_obstacle() const { return nearest_link >= 0; }
};

}  // namespace ntoa
