// ntoa/control/ntoa_controller.hpp - one control step of the paper's scheme family, eq. (6)-(7):
//   e      = f(theta) - r_d
//   v_task = r_d_dot - kP e - kI s + delta            (delta: realisation error of eq. 7, zero on a real arm)
//   qd     = J^+ v_task + kappa V_N V_N^T qd_C         (qd_C: escape velocity, escape_velocity.hpp)
//   s     <- s + h e                                   (discrete-time integral of e, forward rectangle,
//                                                        kept as h * sum(e): see step())
// followed by uniform joint-velocity saturation. Fixed-size throughout; no heap, no exceptions, bounded.
#pragma once

#include "ntoa/enum_names.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/control/saturation.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"

namespace ntoa {

enum class StepStatus : std::uint8_t {
  ok,
  rank_deficient,  // rank(J) < 3: the truncated J^+ leaves the missing task direction uncontrolled
  svd_capped,      // the SVD hit its sweep cap; the command is computed from the unconverged factors
  invalid_input,   // NaN/Inf input, bad step or unconfigured controller: the command is zero
};

inline constexpr std::array<const char*, 4> kStepStatusNames{{"ok", "rank_deficient", "svd_capped", "invalid_input"}};
constexpr const char* to_string(StepStatus s) { return enum_name(s, kStepStatusNames); }

// invalid_loop_config: ControlLoop::configure refused its LoopConfig (refused_field() names the field).
enum class ConfigStatus : std::uint8_t { ok, invalid_model, invalid_params, invalid_obstacle, invalid_loop_config };

inline constexpr std::array<const char*, 5> kConfigStatusNames{
    {"ok", "invalid_model", "invalid_params", "invalid_obstacle", "invalid_loop_config"}};
constexpr const char* to_string(ConfigStatus s) { return enum_name(s, kConfigStatusNames); }

template <typename Scalar, int Joints>
struct StepInput {
  Vector<Scalar, Joints> theta_rad;
  Vector3<Scalar> desired_position_m;    // r_d
  Vector3<Scalar> desired_velocity_mps;  // r_d_dot
  Vector3<Scalar> realisation_error_mps = Vector3<Scalar>::Zero();  // delta(t) of eq. (7)
};

template <typename Scalar, int Joints>
struct StepResult {
  StepStatus status = StepStatus::invalid_input;
  Vector<Scalar, Joints> qd_radps = Vector<Scalar, Joints>::Zero();  // the command, after saturation
  Vector3<Scalar> error_m = Vector3<Scalar>::Zero();                 // e = f(theta) - r_d
  Scalar min_distance_m{};   // d_m: smallest link-obstacle distance (huge when there is no obstacle)
  int nearest_link = -1;
  int escape_active = 0;     // critical points inside d1
  bool contact = false;      // a link touches an obstacle: no escape direction exists there
  bool saturated = false;
  Scalar saturation_factor = Scalar(1);
  bool outside_joint_limits = false;
  // The scalar type clamped a result since the last reset() (Q-format overflow; never for float/double).
  bool arithmetic_saturated = false;
  int rank = 0;
  int svd_sweeps = 0;
};

template <typename Scalar, int Joints, int Links, int MaxObstacles>
class NtoaController {
 public:
  static constexpr int kTaskDim = 3;
  using scalar_type = Scalar;
  using Model = RobotModel<Scalar, Joints, Links>;
  using Obstacles = ObstacleSet<Scalar, MaxObstacles>;
  using Params = SchemeParams<Scalar>;
  using Input = StepInput<Scalar, Joints>;
  using Result = StepResult<Scalar, Joints>;
  using Svd = JacobiSvd<Scalar, kTaskDim, Joints>;

  // Validates and stores everything the step needs; the step itself never allocates or re-validates.
  ConfigStatus configure(const Model& model, const Params& params, const Obstacles& obstacles) {
    configured_ = false;
    if (!model.is_valid()) return ConfigStatus::invalid_model;
    if (!params.is_valid()) return ConfigStatus::invalid_params;
    for (int o = 0; o < obstacles.size(); ++o) {
      if (!obstacles[o].is_valid()) return ConfigStatus::invalid_obstacle;
    }
    model_ = model;
    params_ = params;
    obstacles_ = obstacles;
    configured_ = true;
    reset();
    return ConfigStatus::ok;
  }

  void reset() {
    error_sum_m_.setZero();
    svd_.restart();  // the next step factorises from scratch
    period_s_ = Scalar(0);
    ScalarTraits<Scalar>::clear_saturation();
  }
  bool configured() const { return configured_; }

  // The command for the given integral state, without changing the controller (continuous-time
  // simulation integrates the integral state itself and calls this).
  Result evaluate(const Input& in, const Vector3<Scalar>& integral_m_s) const {
    Result r;
    evaluate(in, integral_m_s, r);
    return r;
  }
  // The same, written into `r` (no Result temporary on the caller's stack).
  void evaluate(const Input& in, const Vector3<Scalar>& integral_m_s, Result& r) const;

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
    if (period_s_ != dt_s) {
      if (period_s_ > Scalar(0)) error_sum_m_ *= period_s_ / dt_s;
      period_s_ = dt_s;
    }
    evaluate(in, integral_m_s(), r);
    if (r.status != StepStatus::invalid_input) error_sum_m_ += r.error_m;
  }

  // s = dt * sum(e), in m s.
  Vector3<Scalar> integral_m_s() const { return period_s_ * error_sum_m_; }
  const Model& model() const { return model_; }
  const Params& params() const { return params_; }
  const Obstacles& obstacles() const { return obstacles_; }
  // The SVD of the last evaluate() (for diagnostics and benchmarks).
  const Svd& last_svd() const { return svd_; }

 private:
  NTOA_NOINLINE void track_task(const Input& in, const Vector3<Scalar>& integral_m_s, Result& r) const;
  NTOA_NOINLINE void add_escape_term(const ChainPose<Scalar, Joints>& pose, Result& r) const;

  Model model_{};
  Params params_{};
  Obstacles obstacles_{};
  Vector3<Scalar> error_sum_m_ = Vector3<Scalar>::Zero();  // sum of e over the steps taken
  Scalar period_s_{};                                       // dt of those steps
  bool configured_ = false;
  // Scratch space of evaluate(), kept as members so the step's stack stays small (docs/performance.md):
  // the controller is one per control core and not reentrant.
  mutable Svd svd_{};
  mutable ChainPose<Scalar, Joints> pose_{};
  mutable Matrix<Scalar, 3, Joints> jacobian_ = Matrix<Scalar, 3, Joints>::Zero();
  mutable CriticalPointSet<Scalar, Links, MaxObstacles> critical_{};
};

template <typename Scalar, int Joints, int Links, int MaxObstacles>
void NtoaController<Scalar, Joints, Links, MaxObstacles>::evaluate(const Input& in, const Vector3<Scalar>& integral_m_s,
                                                                  Result& r) const {
  r = Result{};
  if (!configured_ || !all_finite(in.theta_rad) || !all_finite(in.desired_position_m) ||
      !all_finite(in.desired_velocity_mps) || !all_finite(in.realisation_error_mps) || !all_finite(integral_m_s)) {
    return;  // invalid_input, zero command
  }
  r.outside_joint_limits = !model_.within_joint_limits(in.theta_rad);

  // Phases in separate frames: each returns before the next starts, so the step's stack is the deepest
  // phase (the distance search under add_escape_term), not their sum (docs/performance.md).
  track_task(in, integral_m_s, r);
  add_escape_term(pose_, r);
  Vector<Scalar, Joints>& qd = r.qd_radps;
  r.saturation_factor = saturate_uniformly(qd, model_.joint_velocity_max_radps);
  r.saturated = r.saturation_factor < Scalar(1);
  if (!all_finite(qd)) {  // overflow inside the step: refuse rather than command NaN
    r = Result{};
    return;
  }
  r.arithmetic_saturated = ScalarTraits<Scalar>::saturation_occurred();

  if (svd_.status() == SvdStatus::invalid_input) {
    r.status = StepStatus::invalid_input;
    r.qd_radps.setZero();
  } else if (svd_.status() == SvdStatus::sweep_cap_reached) {
    r.status = StepStatus::svd_capped;
  } else {
    r.status = svd_.rank() < kTaskDim ? StepStatus::rank_deficient : StepStatus::ok;
  }
}

// Forward kinematics, e = f(theta) - r_d, the SVD of J and the tracking command J^+ v_task into r.qd_radps.
template <typename Scalar, int Joints, int Links, int MaxObstacles>
void NtoaController<Scalar, Joints, Links, MaxObstacles>::track_task(const Input& in, const Vector3<Scalar>& integral_m_s,
                                                                    Result& r) const {
  forward_kinematics(model_, in.theta_rad, pose_);
  r.error_m = pose_.end_effector_m() - in.desired_position_m;

  end_effector_jacobian(pose_, jacobian_);
  svd_.update(jacobian_);  // warm: from the last step's factor
  r.rank = svd_.rank();
  r.svd_sweeps = svd_.sweeps();

  const Vector3<Scalar> v_task = in.desired_velocity_mps - params_.kp * r.error_m - params_.ki * integral_m_s +
                                 in.realisation_error_mps;
  r.qd_radps = apply_pseudoinverse(svd_, v_task, params_.damping);
}

// r.qd_radps += kappa * V_N V_N^T qd_C, filling the distance report of r. Distances are computed for every
// scheme (the monitor needs d_m); the escape velocity only when kappa != 0.
template <typename Scalar, int Joints, int Links, int MaxObstacles>
void NtoaController<Scalar, Joints, Links, MaxObstacles>::add_escape_term(const ChainPose<Scalar, Joints>& pose,
                                                                         Result& r) const {
  CriticalPointSet<Scalar, Links, MaxObstacles>& critical = critical_;
  find_critical_points(model_, pose, obstacles_, critical);
  r.min_distance_m = critical.min_distance_m();
  r.nearest_link = critical.nearest < 0 ? -1 : critical.points[static_cast<std::size_t>(critical.nearest)].link;
  r.contact = critical.nearest >= 0 && r.min_distance_m <= contact_distance_m<Scalar>();
  if (!params_.uses_escape()) return;

  const EscapeVelocity<Scalar, Joints> escape = escape_velocity(pose, critical, params_.escape);
  r.escape_active = escape.active;
  r.qd_radps += params_.kappa * project_onto_null_space(svd_, escape.qd_radps);
}

}  // namespace ntoa
