// SPDX-License-Identifier: Apache-2.0
// ntoa/control/ntoa_controller.hpp - one control step of the paper's scheme family, eq. (6)-(7):
//   e      = f(theta) - r_d                           (pose task: e = [f(theta) - r_d; e_o], e_o of
//                                                      orientation_error.hpp, J the geometric Jacobian)
//   v_task = r_d_dot - kP e - kI s + delta            (delta: realisation error of eq. 7, zero on a real arm)
//   qd     = J^+ v_task + kappa V_N V_N^T qd_C         (qd_C: escape velocity, escape_velocity.hpp; in the
//                                                        damper mode instead the QP of clearance_constraint.hpp)
//   s     <- s + h e                                   (discrete-time integral of e, forward rectangle,
//                                                        kept as h * sum(e): see step())
// followed by uniform joint-velocity saturation. Fixed-size throughout; no heap, no exceptions, bounded.
#pragma once

#include "ntoa/enum_names.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/control/config_status.hpp"
#include "ntoa/control/controller_features.hpp"
#include "ntoa/control/controller_workspace.hpp"
#include "ntoa/control/saturation_window.hpp"
#include "ntoa/avoidance/clearance_constraint.hpp"
#include "ntoa/control/joint_limits.hpp"
#include "ntoa/control/saturation.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/control/step_result.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"

namespace ntoa {

// The controller for a robot model type (which fixes the scalar, the joints and the links) and an obstacle
// capacity. Lifecycle: configure() validates and stores the model, the gains and the obstacles and resets
// the state; step() runs one cycle. The state is the integral of e (kept as a sum) and the SVD factor the
// next step warm-starts from; only step(), evaluate_warm(), reset() and configure() change it.
// set_obstacles()/set_obstacle() replace obstacles between steps and keep the state.
//
// Not reentrant: step() uses the controller's own workspace (one controller per control task), and
// controllers of one fixed-point type must not preempt each other (SaturationWindow). evaluate() is const
// and pure (bit-identical on repeat); its workspace is the caller's.
template <typename ModelType, int MaxObstacles, int TaskDim = kPositionTask,
          unsigned Features = controller_feature::kDefault>
class NtoaController {
 public:
  using Model = ModelType;
  using Scalar = typename Model::scalar_type;
  static constexpr int kJoints = Model::kJoints;
  static constexpr int kLinks = Model::kLinks;
  static constexpr int kTaskDim = TaskDim;
  static constexpr unsigned kFeatures = Features;
  static constexpr bool kHasJointLimitTerm = (Features & controller_feature::kJointLimitTerm) != 0u;
  static constexpr bool kHasClearanceConstraint = (Features & controller_feature::kClearanceConstraint) != 0u;
  static_assert(TaskDim == kPositionTask || TaskDim == kPoseTask, "the task is the position (3) or the pose (6)");
  static_assert(kJoints >= TaskDim, "the arm needs at least as many joints as the task has dimensions");
  // An escape needs a null space: n - m >= 1 (a pose task on a 6-joint arm has none; configure refuses it).
  static constexpr bool kHasNullSpace = kJoints > TaskDim;
  using scalar_type = Scalar;
  using Obstacles = ObstacleSet<Scalar, MaxObstacles>;
  using Params = SchemeParams<Scalar>;
  using Input = StepInput<Scalar, kJoints, TaskDim>;
  using Result = StepResult<Scalar, kJoints, TaskDim>;
  using Workspace = ControllerWorkspace<Model, MaxObstacles, TaskDim, kHasClearanceConstraint>;
  using Svd = JacobiSvd<Scalar, kTaskDim, kJoints>;
  using TaskVector = Vector<Scalar, TaskDim>;

  // The parameter configure() refuses as invalid_params (out of range, or a term this type lacks), or none.
  static ParamsField refused_field(const Params& params) {
    const ParamsField f = params.first_invalid_field();
    if (f != ParamsField::none) return f;
    if (!kHasNullSpace && params.uses_escape()) return ParamsField::kappa_without_null_space;
    if (!kHasJointLimitTerm && params.keep_joint_limits) return ParamsField::joint_limits_not_compiled;
    if (!kHasClearanceConstraint && params.uses_damper()) return ParamsField::damper_not_compiled;
    return ParamsField::none;
  }

  // Validates and stores everything the step needs; the step itself never allocates or re-validates.
  // A refusal changes nothing (a configured controller keeps its configuration and state).
  ConfigStatus configure(const Model& model, const Params& params, const Obstacles& obstacles) {
    if (!model.is_valid()) return ConfigStatus::invalid_model;
    // (obstacles: a set holds valid ones only)
    if (refused_field(params) != ParamsField::none) return ConfigStatus::invalid_params;
    model_ = model;
    params_ = params;
    obstacles_ = obstacles;
    configured_ = true;
    reset();
    return ConfigStatus::ok;
  }

  // Replaces the obstacle set between steps; the integral and the warm SVD are kept. A set holds valid
  // obstacles only: ObstacleSet::add and replace refuse the others.
  ConfigStatus set_obstacles(const Obstacles& obstacles) {
    if (!configured_) return ConfigStatus::not_configured;
    obstacles_ = obstacles;
    return ConfigStatus::ok;
  }
  // Replaces obstacle `index` (0 <= index < obstacles().size()); an invalid obstacle or index is refused
  // (invalid_obstacle) and the previous one stays.
  ConfigStatus set_obstacle(int index, const Obstacle<Scalar>& obstacle) {
    if (!configured_) return ConfigStatus::not_configured;
    return obstacles_.replace(index, obstacle) ? ConfigStatus::ok : ConfigStatus::invalid_obstacle;
  }

  void reset() {
    error_sum_m_.setZero();
    workspace_.svd.restart();  // the next step factorises from scratch
    if constexpr (kHasClearanceConstraint) workspace_.clearance.forget_warm_start();  // and solves cold
    period_s_ = Scalar(0);
    saturated_steps_ = 0;
  }
  bool configured() const { return configured_; }

  // The command for the given integral state, without changing the controller: the SVD starts from the
  // factor the next step() would start from, in the caller's workspace. Pure: the same input gives the
  // same result, bit for bit, however often it is called.
  void evaluate(const Input& in, const TaskVector& integral_m_s, Workspace& ws, Result& r) const {
    ws.svd = workspace_.svd;
    if constexpr (kHasClearanceConstraint) {
      if (params_.uses_damper()) ws.clearance = workspace_.clearance;
    }
    const SaturationWindow<Scalar> saturation;
    compute(in, integral_m_s, ws, r);
    note_saturation(saturation, r);
  }
  // The same with a workspace on the stack (kilobytes, more with the damper mode's solver: for hosts and
  // tests, not for a control task's stack budget).
  Result evaluate(const Input& in, const TaskVector& integral_m_s) const {
    Workspace ws;
    Result r;
    evaluate(in, integral_m_s, ws, r);
    return r;
  }
  // The warm-start path of a continuous-time simulation, which integrates the integral state itself:
  // evaluate() whose SVD factor becomes the warm start of the next call (so it changes the controller).
  void evaluate_warm(const Input& in, const TaskVector& integral_m_s, Result& r) {
    const SaturationWindow<Scalar> saturation;
    compute(in, integral_m_s, workspace_, r);
    note_saturation(saturation, r);
  }
  Result evaluate_warm(const Input& in, const TaskVector& integral_m_s) {
    Result r;
    evaluate_warm(in, integral_m_s, r);
    return r;
  }

  // One discrete-time control cycle of period dt_s: evaluate, then s <- s + dt e.
  // An invalid input leaves the integral untouched.
  //
  // The state is kept as the plain sum of the errors, s = dt * sum(e): the increments are then e itself
  // (micrometres: thousands of ulp in Q31.32) rather than dt * e (a few ulp), so fixed-point rounding does
  // not accumulate in the integral. A change of dt rescales the sum so that s is continuous.
  Result step(const Input& in, Scalar dt_s) {
    Result r;
    step(in, dt_s, r);
    return r;
  }
  // The same, written into `r`: the control loop's form, which keeps Result temporaries off the stack
  // underneath the step (docs/performance.md, step stack budget).
  void step(const Input& in, Scalar dt_s, Result& r) {
    if (!math::is_finite(dt_s) || !(dt_s > Scalar(0))) {
      r = Result{};
      return;
    }
    const SaturationWindow<Scalar> saturation;  // the integral's update belongs to the step's verdict too
    if (period_s_ != dt_s) {
      if (period_s_ > Scalar(0)) error_sum_m_ *= period_s_ / dt_s;
      period_s_ = dt_s;
    }
    compute(in, integral_m_s(), workspace_, r);
    if (r.status != StepStatus::invalid_input) add_task_error(r, error_sum_m_);
    note_saturation(saturation, r);
    if (r.has(StepCondition::arithmetic_saturated)) ++saturated_steps_;
  }

  // s = dt * sum(e), in m s (a pose task's last three in rad s).
  TaskVector integral_m_s() const { return period_s_ * error_sum_m_; }
  // Steps since reset() in which the scalar type clamped a result (always 0 in float and double).
  std::uint32_t arithmetic_saturated_steps() const { return saturated_steps_; }
  const Model& model() const { return model_; }
  const Params& params() const { return params_; }
  const Obstacles& obstacles() const { return obstacles_; }
  // The damper mode: the shortfall t (m/s) of the last step()'s least-violating command, 0 when its
  // constraints held (clearance_constraint.hpp).
  Scalar last_clearance_violation_mps() const {
    if constexpr (kHasClearanceConstraint) return workspace_.clearance.violation_mps();
    return Scalar(0);
  }
  // The SVD of the last step() or evaluate_warm(): the next one's warm start (diagnostics, benchmarks).
  const Svd& last_svd() const { return workspace_.svd; }

 private:
  void compute(const Input& in, const TaskVector& integral_m_s, Workspace& ws, Result& r) const;
  static bool reference_is_valid(const Input& in);
  static void add_task_error(const Result& r, TaskVector& sum) {
    sum.template head<3>() += r.error_m;
    if constexpr (TaskDim == kPoseTask) sum.template tail<3>() += r.orientation_error_rad;
  }
  static void note_saturation(const SaturationWindow<Scalar>& saturation, Result& r) {
    if (!saturation.occurred() || r.status == StepStatus::invalid_input) return;
    r.conditions.set(StepCondition::arithmetic_saturated);
    r.status = status_of(r.conditions);
  }
  NTOA_NOINLINE void track_task(const Input& in, const TaskVector& integral_m_s, Workspace& ws, Result& r) const;
  TaskVector task_velocity(const Input& in, const TaskVector& integral_m_s, const Result& r) const;
  NTOA_NOINLINE void add_escape_term(Workspace& ws, Result& r) const;
  NTOA_NOINLINE void keep_joint_limits(const Input& in, const TaskVector& integral_m_s, Workspace& ws, Result& r) const;
  NTOA_NOINLINE void constrain_clearance(const Input& in, Workspace& ws, Result& r) const;
  // The solver's part, a template so that a controller without the feature (whose workspace has no solver)
  // can still be instantiated explicitly.
  template <typename ClearanceWorkspace>
  void constrain_clearance_with_solver(const Input& in, ClearanceWorkspace& ws, Result& r) const;
  void judge(SvdStatus task_svd, Result& r) const;

  Model model_{};
  Params params_{};
  Obstacles obstacles_{};
  TaskVector error_sum_m_ = TaskVector::Zero();  // sum of e over the steps taken
  Scalar period_s_{};                            // dt of those steps
  std::uint32_t saturated_steps_ = 0;
  bool configured_ = false;
  // step()'s scratch space, a member so the step's stack stays small (docs/performance.md).
  Workspace workspace_{};
};

}  // namespace ntoa

#include "ntoa/control/ntoa_controller_impl.hpp"  // IWYU pragma: export
