// SPDX-License-Identifier: Apache-2.0
// ntoa/control/ntoa_controller_impl.hpp - the definitions of NtoaController's step (ntoa_controller.hpp, which
// includes this file at its end; not to be included alone): the verdict, the tracking command, v_task, the
// joint-limit term and the damper mode's QP, each beside the equation it implements.
#pragma once

#include "ntoa/control/ntoa_controller.hpp"

namespace ntoa {

template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::compute(const Input& in,
                                                                         const TaskVector& integral_m_s, Workspace& ws,
                                                                         Result& r) const {
  r = Result{};
  if (!configured_ || !reference_is_valid(in) || !all_finite(integral_m_s)) return;  // invalid_input, zero command
  if (!model_.within_joint_limits(in.theta_rad)) r.conditions.set(StepCondition::outside_joint_limits);

  // Phases in separate frames: each returns before the next starts, so the step's stack is the deepest
  // phase (the distance search under add_escape_term), not their sum (docs/performance.md).
  track_task(in, integral_m_s, ws, r);
  const SvdStatus task_svd = ws.svd.status();  // the joint-limit term re-uses the SVD's space
  add_escape_term(ws, r);
  bool constrained = false;  // the damper mode's QP, which holds the joint-limit bounds itself
  if constexpr (kHasClearanceConstraint) {
    constrained = params_.uses_damper();
    if (constrained) constrain_clearance(in, ws, r);
  }
  if constexpr (kHasJointLimitTerm) {
    if (params_.keep_joint_limits && !constrained) keep_joint_limits(in, integral_m_s, ws, r);
  }
  Vector<Scalar, kJoints>& qd = r.qd_radps;
  r.saturation_factor = saturate_uniformly(qd, model_.joint_velocity_max_radps);
  if (r.saturation_factor < Scalar(1)) r.conditions.set(StepCondition::velocity_saturated);
  if (!all_finite(qd)) {  // overflow inside the step: refuse rather than command NaN
    r = Result{};
    return;
  }
  judge(task_svd, r);
}

// The verdict: the SVD's outcome joins the conditions, then status_of() decides.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::judge(SvdStatus task_svd, Result& r) const {
  if (task_svd == SvdStatus::invalid_input) {
    r.status = StepStatus::invalid_input;
    r.qd_radps.setZero();
    return;
  }
  if (task_svd == SvdStatus::sweep_cap_reached) r.conditions.set(StepCondition::svd_capped);
  if (r.rank < kTaskDim) r.conditions.set(StepCondition::rank_deficient);
  r.status = status_of(r.conditions);
}

template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
bool NtoaController<ModelType, MaxObstacles, TaskDim, Features>::reference_is_valid(const Input& in) {
  if (!all_finite(in.theta_rad) || !all_finite(in.desired_position_m) || !all_finite(in.desired_velocity_mps) ||
      !all_finite(in.realisation_error_mps)) {
    return false;
  }
  if constexpr (TaskDim == kPoseTask) {
    const auto& o = in.orientation;
    return o.desired.is_valid() && all_finite(o.desired_angular_velocity_radps) &&
           all_finite(o.realisation_error_radps);
  }
  return true;
}

// Forward kinematics, e = f(theta) - r_d (and e_o), the SVD of J and the tracking command J^+ v_task into
// r.qd_radps.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::track_task(const Input& in,
                                                                            const TaskVector& integral_m_s,
                                                                            Workspace& ws, Result& r) const {
  forward_kinematics(model_, in.theta_rad, ws.pose);
  r.error_m = ws.pose.end_effector_m() - in.desired_position_m;
  if constexpr (TaskDim == kPoseTask) {
    r.orientation_error_rad = orientation_error(ws.pose.end_effector_rotation(), in.orientation.desired);
  }
  task_jacobian(ws.pose, ws.jacobian);
  ws.svd.update(ws.jacobian);  // warm: from the factor the workspace holds
  r.rank = ws.svd.rank();
  r.svd_sweeps = ws.svd.sweeps();
  r.qd_radps = apply_pseudoinverse(ws.svd, task_velocity(in, integral_m_s, r), params_.damping);
}

// v_task = r_d_dot - kP e - kI s + delta, with the rotational gains on a pose task's orientation rows.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
auto NtoaController<ModelType, MaxObstacles, TaskDim, Features>::task_velocity(const Input& in,
                                                                               const TaskVector& integral_m_s,
                                                                               const Result& r) const -> TaskVector {
  if constexpr (TaskDim == kPositionTask) {
    return in.desired_velocity_mps - params_.kp * r.error_m - params_.ki * integral_m_s + in.realisation_error_mps;
  } else {
    const auto& o = in.orientation;
    TaskVector v;
    v.template head<3>() = in.desired_velocity_mps - params_.kp * r.error_m -
                           params_.ki * Vector3<Scalar>(integral_m_s.template head<3>()) + in.realisation_error_mps;
    v.template tail<3>() = o.desired_angular_velocity_radps - params_.kp_rotation * r.orientation_error_rad -
                           params_.ki_rotation * Vector3<Scalar>(integral_m_s.template tail<3>()) +
                           o.realisation_error_radps;
    return v;
  }
}

// The joint-limit term (joint_limits.hpp) on the scheme's command; nothing more to do while every joint is
// within its bounds. It factorises J W in the workspace's SVD and Jacobian (their task values are recorded
// in r before; the next step warm-starts from the J W factor, as good a start as J's, and last_svd() is
// that factor), keeping the step's stack within its budget. The braking law takes the period of the last
// step() (0 before the first and after reset(): then sqrt(2 a d), the continuous-time law), so evaluate()
// gives the command the next step() of the same period would.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::keep_joint_limits(const Input& in,
                                                                                   const TaskVector& integral_m_s,
                                                                                   Workspace& ws, Result& r) const {
  const JointVelocityBounds<Scalar, kJoints> bounds = joint_velocity_bounds(model_, in.theta_rad, period_s_);
  if (furthest_beyond(r.qd_radps, bounds) < 0) return;
  // The escape velocity again (add_escape_term added only its projection): computed twice on the rare steps
  // with a joint at a bound, rather than held in the workspace on every step (RAM the M3 does not have).
  Vector<Scalar, kJoints> escape = Vector<Scalar, kJoints>::Zero();
  if constexpr (kHasNullSpace) {
    if (params_.uses_escape())
      escape = params_.kappa * escape_velocity(model_, ws.pose, ws.critical, params_.escape).qd_radps;
  }
  const JointLimitOutcome o = keep_within_bounds(ws.jacobian, task_velocity(in, integral_m_s, r), escape, bounds,
                                                 params_.damping, ws.svd, r.qd_radps);
  if (o.active) r.conditions.set(StepCondition::joint_limits_active);
  if (o.task_violated) r.conditions.set(StepCondition::task_violated);
}

// The damper mode: r.qd_radps (J^+ v_task) becomes the clearance QP's command, within the joint velocity
// limits and, with keep_joint_limits, the joint-limit term's braking bounds (joint_limits.hpp).
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::constrain_clearance(const Input& in, Workspace& ws,
                                                                                     Result& r) const {
  if constexpr (kHasClearanceConstraint) constrain_clearance_with_solver(in, ws, r);
}

template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
template <typename ClearanceWorkspace>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::constrain_clearance_with_solver(const Input& in,
                                                                                                 ClearanceWorkspace& ws,
                                                                                                 Result& r) const {
  Vector<Scalar, kJoints> upper = model_.joint_velocity_max_radps, lower = -model_.joint_velocity_max_radps;
  if (params_.keep_joint_limits) {
    const JointVelocityBounds<Scalar, kJoints> braking = joint_velocity_bounds(model_, in.theta_rad, period_s_);
    upper = upper.cwiseMin(braking.upper_radps);
    lower = lower.cwiseMax(braking.lower_radps);
  }
  const Vector<Scalar, kJoints> tracking = r.qd_radps;
  const ClearanceOutcome o = ws.clearance.solve(model_, ws.pose, obstacles_, ws.critical, params_.damper, ws.svd,
                                                tracking, lower, upper, r.qd_radps);
  r.clearance_rows = o.damper_rows;
  if (o.active_damper_rows > 0) r.conditions.set(StepCondition::clearance_active);
  if (o.infeasible) r.conditions.set(StepCondition::clearance_infeasible);
  if (o.unsolved) r.conditions.set(StepCondition::clearance_unsolved);
  if (o.dropped_damper_rows > 0) r.conditions.set(StepCondition::clearance_rows_dropped);
  // A joint the QP held at a bound: at its velocity limit (as the escape mode's saturation would have
  // scaled it), or at the joint-limit term's tighter braking bound.
  for (int j = 0; j < kJoints; ++j) {
    const bool upper_held = (o.held_at_upper >> j) & 1u, lower_held = (o.held_at_lower >> j) & 1u;
    if (!upper_held && !lower_held) continue;
    const bool braking =
        upper_held ? upper(j) < model_.joint_velocity_max_radps(j) : lower(j) > -model_.joint_velocity_max_radps(j);
    r.conditions.set(braking ? StepCondition::joint_limits_active : StepCondition::velocity_saturated);
  }
}

// r.qd_radps += kappa * V_N V_N^T qd_C, filling the distance report of r. Distances are computed for every
// scheme (the monitor needs d_m); the escape velocity only when kappa != 0.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::add_escape_term(Workspace& ws, Result& r) const {
  CriticalPointSet<Scalar, kLinks, MaxObstacles>& critical = ws.critical;
  find_critical_points(model_, ws.pose, obstacles_, critical);
  r.min_distance_m = critical.min_distance_m();
  r.nearest_link = critical.nearest < 0 ? -1 : critical.points[static_cast<std::size_t>(critical.nearest)].link;
  if (critical.nearest >= 0 && r.min_distance_m <= contact_distance_m<Scalar>())
    r.conditions.set(StepCondition::contact);
  if (!params_.uses_escape()) return;

  if constexpr (kHasNullSpace) {
    const EscapeVelocity<Scalar, kJoints> escape = escape_velocity(model_, ws.pose, critical, params_.escape);
    r.escape_points = escape.active;
    if (escape.active > 0) r.conditions.set(StepCondition::escape_active);
    r.qd_radps += params_.kappa * project_onto_null_space(ws.svd, escape.qd_radps);
  }
}

}  // namespace ntoa
