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
#include "ntoa/avoidance/clearance_constraint.hpp"
#include "ntoa/control/joint_limits.hpp"
#include "ntoa/control/saturation.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/control/step_result.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"

namespace ntoa {

// What a controller type compiles in beyond the paper's scheme: an image pays (in flash) only for what it
// names. The joint-limit term costs about 2.4 KiB of Q31.32 code on a Cortex-M3, the clearance constraint
// (the damper mode) its solver's code and workspace (PA10: 2.5 KiB in float, 4.8 KiB in double and Q31.32,
// of a controller of 4.4 and 8.4 KiB); a controller
// without a feature refuses parameters that ask for it (invalid_params). The default, kDefault, leaves the
// clearance constraint out: its solver also doubles the compile time of every translation unit that
// instantiates a controller; name kAll (or kClearanceConstraint) to get the damper mode.
namespace controller_feature {
inline constexpr unsigned kJointLimitTerm = 1u << 0;
inline constexpr unsigned kClearanceConstraint = 1u << 1;
inline constexpr unsigned kPaperScheme = 0u;
inline constexpr unsigned kAll = kJointLimitTerm | kClearanceConstraint;
inline constexpr unsigned kDefault = kJointLimitTerm;
}  // namespace controller_feature

// invalid_loop_config: ControlLoop::configure refused its LoopConfig (refused_field() names the field).
// not_configured: a runtime update (set_obstacles) before configure().
enum class ConfigStatus : std::uint8_t { ok, invalid_model, invalid_params, invalid_obstacle, invalid_loop_config, not_configured };

inline constexpr std::array<const char*, 6> kConfigStatusNames{
    {"ok", "invalid_model", "invalid_params", "invalid_obstacle", "invalid_loop_config", "not_configured"}};
constexpr const char* to_string(ConfigStatus s) { return enum_name(s, kConfigStatusNames); }

template <typename Scalar, int Joints, bool Clearance>
struct ClearanceScratch {
  ClearanceSolver<Scalar, Joints> clearance{};
};
template <typename Scalar, int Joints>
struct ClearanceScratch<Scalar, Joints, false> {};  // an empty base: no byte of RAM without the feature

// The scratch space of one evaluation. Its SVD is also the warm start of the next: Jacobi sweeps begin
// from the factor it holds (jacobi_svd.hpp); so is the clearance solver's active set (dense_qp.hpp).
template <typename Model, int MaxObstacles, int TaskDim = kPositionTask, bool Clearance = true>
struct ControllerWorkspace : ClearanceScratch<typename Model::scalar_type, Model::kJoints, Clearance> {
  using Scalar = typename Model::scalar_type;
  JacobiSvd<Scalar, TaskDim, Model::kJoints> svd{};
  ChainPose<Scalar, Model::kJoints, Model::kFeatures> pose{};
  Matrix<Scalar, TaskDim, Model::kJoints> jacobian = Matrix<Scalar, TaskDim, Model::kJoints>::Zero();
  CriticalPointSet<Scalar, Model::kLinks, MaxObstacles> critical{};
};

// The scalar type's saturation flag is one per type (a sticky flag, like a DSP's); each evaluation reads
// only its own part of it: cleared on entry, read on exit, what was raised before restored. So controllers
// of one fixed-point type see each other's clamps only if one preempts another mid-step: run them in one
// task (or at one interrupt priority).
template <typename Scalar>
class SaturationWindow {
 public:
  SaturationWindow() : raised_before_(ScalarTraits<Scalar>::saturation_occurred()) { ScalarTraits<Scalar>::clear_saturation(); }
  ~SaturationWindow() {
    if (raised_before_) ScalarTraits<Scalar>::raise_saturation();
  }
  SaturationWindow(const SaturationWindow&) = delete;
  SaturationWindow& operator=(const SaturationWindow&) = delete;
  SaturationWindow(SaturationWindow&&) = delete;
  SaturationWindow& operator=(SaturationWindow&&) = delete;
  bool occurred() const { return ScalarTraits<Scalar>::saturation_occurred(); }

 private:
  bool raised_before_;
};

// The controller for a robot model type (which fixes the scalar, the joints and the links) and an obstacle
// capacity. Lifecycle: configure() validates and stores the model, the gains and the obstacles and resets
// the state; step() runs one cycle. The state is the integral of e (kept as a sum) and the SVD factor the
// next step warm-starts from; only step(), evaluate_warm(), reset() and configure() change it.
// set_obstacles()/set_obstacle() replace obstacles between steps and keep the state.
//
// Not reentrant: step() uses the controller's own workspace (one controller per control task), and
// controllers of one fixed-point type must not preempt each other (SaturationWindow). evaluate() is const
// and pure (bit-identical on repeat); its workspace is the caller's.
template <typename ModelType, int MaxObstacles, int TaskDim = kPositionTask, unsigned Features = controller_feature::kDefault>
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

  // Validates and stores everything the step needs; the step itself never allocates or re-validates.
  // A refusal changes nothing (a configured controller keeps its configuration and state).
  ConfigStatus configure(const Model& model, const Params& params, const Obstacles& obstacles) {
    if (!model.is_valid()) return ConfigStatus::invalid_model;
    if (!params.is_valid()) return ConfigStatus::invalid_params;  // obstacles: a set holds valid ones only
    if (!kHasNullSpace && params.uses_escape()) return ConfigStatus::invalid_params;
    if (!kHasJointLimitTerm && params.keep_joint_limits) return ConfigStatus::invalid_params;
    if (!kHasClearanceConstraint && params.uses_damper()) return ConfigStatus::invalid_params;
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
  // The same with a workspace on the stack (about 1-3 KiB with the PA10, 3-6 KiB more with the damper mode's
  // solver: for hosts and tests, not for a control task's stack budget).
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
  Scalar period_s_{};                                       // dt of those steps
  std::uint32_t saturated_steps_ = 0;
  bool configured_ = false;
  // step()'s scratch space, a member so the step's stack stays small (docs/performance.md).
  Workspace workspace_{};
};

template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::compute(const Input& in, const TaskVector& integral_m_s,
                                                               Workspace& ws, Result& r) const {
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
    return o.desired.is_valid() && all_finite(o.desired_angular_velocity_radps) && all_finite(o.realisation_error_radps);
  }
  return true;
}

// Forward kinematics, e = f(theta) - r_d (and e_o), the SVD of J and the tracking command J^+ v_task into
// r.qd_radps.
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::track_task(const Input& in, const TaskVector& integral_m_s,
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
auto NtoaController<ModelType, MaxObstacles, TaskDim, Features>::task_velocity(const Input& in, const TaskVector& integral_m_s,
                                                                     const Result& r) const -> TaskVector {
  if constexpr (TaskDim == kPositionTask) {
    return in.desired_velocity_mps - params_.kp * r.error_m - params_.ki * integral_m_s + in.realisation_error_mps;
  } else {
    const auto& o = in.orientation;
    TaskVector v;
    v.template head<3>() = in.desired_velocity_mps - params_.kp * r.error_m -
                           params_.ki * Vector3<Scalar>(integral_m_s.template head<3>()) + in.realisation_error_mps;
    v.template tail<3>() = o.desired_angular_velocity_radps - params_.kp_rotation * r.orientation_error_rad -
                           params_.ki_rotation * Vector3<Scalar>(integral_m_s.template tail<3>()) + o.realisation_error_radps;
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
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::keep_joint_limits(const Input& in, const TaskVector& integral_m_s,
                                                                                   Workspace& ws, Result& r) const {
  const JointVelocityBounds<Scalar, kJoints> bounds = joint_velocity_bounds(model_, in.theta_rad, period_s_);
  if (furthest_beyond(r.qd_radps, bounds) < 0) return;
  // The escape velocity again (add_escape_term added only its projection): computed twice on the rare steps
  // with a joint at a bound, rather than held in the workspace on every step (RAM the M3 does not have).
  Vector<Scalar, kJoints> escape = Vector<Scalar, kJoints>::Zero();
  if constexpr (kHasNullSpace) {
    if (params_.uses_escape()) escape = params_.kappa * escape_velocity(model_, ws.pose, ws.critical, params_.escape).qd_radps;
  }
  const JointLimitOutcome o = keep_within_bounds(ws.jacobian, task_velocity(in, integral_m_s, r), escape, bounds,
                                                 params_.damping, ws.svd, r.qd_radps);
  if (o.active) r.conditions.set(StepCondition::joint_limits_active);
  if (o.task_violated) r.conditions.set(StepCondition::task_violated);
}

// The damper mode: r.qd_radps (J^+ v_task) becomes the clearance QP's command, within the joint velocity
// limits and, with keep_joint_limits, the joint-limit term's braking bounds (joint_limits.hpp).
template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::constrain_clearance(const Input& in, Workspace& ws, Result& r) const {
  if constexpr (kHasClearanceConstraint) constrain_clearance_with_solver(in, ws, r);
}

template <typename ModelType, int MaxObstacles, int TaskDim, unsigned Features>
template <typename ClearanceWorkspace>
void NtoaController<ModelType, MaxObstacles, TaskDim, Features>::constrain_clearance_with_solver(const Input& in, ClearanceWorkspace& ws,
                                                                                                 Result& r) const {
  Vector<Scalar, kJoints> upper = model_.joint_velocity_max_radps, lower = -model_.joint_velocity_max_radps;
  if (params_.keep_joint_limits) {
    const JointVelocityBounds<Scalar, kJoints> braking = joint_velocity_bounds(model_, in.theta_rad, period_s_);
    upper = upper.cwiseMin(braking.upper_radps);
    lower = lower.cwiseMax(braking.lower_radps);
  }
  const Vector<Scalar, kJoints> tracking = r.qd_radps;
  const ClearanceOutcome o =
      ws.clearance.solve(model_, ws.pose, obstacles_, ws.critical, params_.damper, ws.svd, tracking, lower, upper, r.qd_radps);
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
    const bool braking = upper_held ? upper(j) < model_.joint_velocity_max_radps(j) : lower(j) > -model_.joint_velocity_max_radps(j);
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
  if (critical.nearest >= 0 && r.min_distance_m <= contact_distance_m<Scalar>()) r.conditions.set(StepCondition::contact);
  if (!params_.uses_escape()) return;

  if constexpr (kHasNullSpace) {
    const EscapeVelocity<Scalar, kJoints> escape = escape_velocity(model_, ws.pose, critical, params_.escape);
    r.escape_points = escape.active;
    if (escape.active > 0) r.conditions.set(StepCondition::escape_active);
    r.qd_radps += params_.kappa * project_onto_null_space(ws.svd, escape.qd_radps);
  }
}

}  // namespace ntoa
