// SPDX-License-Identifier: Apache-2.0
// simulator.cpp - a run of the firmware controller against the cell's arm (simulator.hpp): its refusals,
// the direct runs (eq. (7) as an ODE, Dormand-Prince 5(4), or discrete at the control rate) and the bus runs.
#include "ntoa/sim/simulator.hpp"

#include <cmath>
#include <cstdio>

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/sim/config_refusal.hpp"
#include "bus/bus_run.hpp"
#include "world/monitor.hpp"

namespace ntoa::sim {

double theorem4_bound(double kp, double ki, double max_abs_noise) {
  const double disc = kp * kp - 4.0 * ki;
  if (!(disc > 0.0)) return -1.0;
  return 2.0 * std::sqrt(3.0 / disc) * max_abs_noise;
}

namespace {

// The input of a step at time t: the circle, the noise of eq. (7) on the position rows, and for a pose task
// the desired orientation (desired_tool_rotation: the path's, else the tool's initial one).
template <int Joints, int TaskDim>
StepInput<double, Joints, TaskDim> input_at(const cell::CellReference& reference, const NoiseSpec& noise, double t,
                                            const Vector<double, Joints>& theta) {
  StepInput<double, Joints, TaskDim> in{theta, Vector3<double>::Zero(), Vector3<double>::Zero(), noise.at(t)};
  app::set_reference(in, reference.at<double, TaskDim>(t));
  return in;
}

template <typename Scalar, int Joints, int TaskDim>
StepInput<Scalar, Joints, TaskDim> cast_input(const StepInput<double, Joints, TaskDim>& in) {
  StepInput<Scalar, Joints, TaskDim> out{scalar_cast<Scalar>(in.theta_rad), scalar_cast<Scalar>(in.desired_position_m),
                                         scalar_cast<Scalar>(in.desired_velocity_mps),
                                         scalar_cast<Scalar>(in.realisation_error_mps)};
  if constexpr (TaskDim == kPoseTask) {
    out.orientation.desired = quaternion_cast<Scalar>(in.orientation.desired);
  }
  return out;
}

// A run refused before it started: its input, not the scheme, was at fault.
void refuse(RunResult& r, const cell::Refusal& why) {
  r.failed = true;
  r.outcome = Outcome::input_rejected;
  r.reason = why.message();
}

// The direct runs of one arm (model type Model, in double) and one task dimension.
template <typename Model, int TaskDim>
class ArmRun {
 public:
  static constexpr int kJoints = Model::kJoints;
  using Joints = Vector<double, kJoints>;
  static_assert(std::is_same_v<Model, cell::ArmModel<kJoints>>,
                "the cell's arm type, whose controllers are compiled once");
  template <typename Scalar>
  using ControllerIn = cell::ArmController<Scalar, kJoints, TaskDim>;

  ArmRun(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
         const Model& model, Monitor<Model>& m, RunResult& r)
      : sc_(sc), o_(o), noise_(noise), params_(params), model_(model), m_(m), r_(r), reference_(sc) {}

  // The closed loop of eq. (7) as an ODE in (theta, int e), adaptive Dormand-Prince 5(4).
  void continuous() {
    ControllerIn<double> c;
    if (!configure(c)) return;
    using State = Vector<double, kJoints + TaskDim>;  // theta, int e (the task error)
    State x = State::Zero();
    x.template head<kJoints>() = Joints(sc_.theta0_rad);
    const auto evaluate = [&](double t, const State& xs) {
      return c.evaluate_warm(input_at<kJoints, TaskDim>(reference_, noise_, t, xs.template head<kJoints>()),
                             xs.template tail<TaskDim>());
    };
    const auto rhs = [&](double t, const State& xs, State& dx) {
      const auto s = evaluate(t, xs);
      if (s.status == StepStatus::invalid_input) return false;
      dx.template head<kJoints>() = s.qd_radps;
      dx.template segment<3>(kJoints) = s.error_m;
      if constexpr (TaskDim == kPoseTask) dx.template tail<3>() = s.orientation_error_rad;
      return true;
    };
    const auto observe = [&](double t, const State& xs) {
      return m_.observe(t, evaluate(t, xs), Joints(xs.template head<kJoints>()));
    };
    observe(0.0, x);
    IntegratorStats stats;
    const bool ok =
        integrate_dopri5<kJoints + TaskDim>(rhs, observe, 0.0, sc_.path.duration_s, x, o_.integrator, stats);
    if (!ok && !r_.failed)
      m_.fail(r_.final_time_s, "the integrator failed (step size underflow, more than 1e7 steps, or invalid state)");
    r_.steps = stats.accepted;
    r_.evaluations = stats.evaluations + stats.accepted + 1;
  }

  // The firmware loop as deployed, in the controller's own scalar type; the plant stays in double.
  template <typename Scalar>
  void discrete() {
    ControllerIn<Scalar> c;
    if (!configure(c)) return;
    const double h = 1.0 / o_.rate_hz;
    const Scalar h_scalar = ScalarTraits<Scalar>::from_double(h);
    const long steps = std::lround(sc_.path.duration_s * o_.rate_hz);
    Joints theta = sc_.theta0_rad;
    for (long k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * h;
      const auto in = cast_input<Scalar>(input_at<kJoints, TaskDim>(reference_, noise_, t, theta));
      move_obstacles(c, t);
      const auto s = to_double_result(c.step(in, h_scalar));
      if (s.status == StepStatus::invalid_input) {
        m_.fail(t, "the controller refused its input");
        break;
      }
      r_.arithmetic_saturated = r_.arithmetic_saturated || s.has(StepCondition::arithmetic_saturated);
      if (!m_.observe(t, s, theta)) break;
      theta += h * s.qd_radps;  // zero-order hold on an integrator: exact
      r_.steps = k + 1;
    }
    r_.evaluations = r_.steps;
  }

 private:
  template <typename Controller>
  bool configure(Controller& c) {
    using Scalar = typename Controller::scalar_type;
    ObstacleSet<Scalar, kMaxObstacles> obstacles;
    for (const auto& ob : sc_.obstacles) obstacles.add(ob.template cast<Scalar>());
    const auto params = params_.template cast<Scalar>();
    const ConfigStatus cs = c.configure(model_.template cast<Scalar>(), params, obstacles);
    if (const cell::MaybeRefusal refusal = config_refusal<Controller>(cs, params)) return reject(*refusal);
    return true;
  }
  // A moving obstacle where it is at t, with its velocity then (a perception that is exact and instant).
  template <typename Controller>
  void move_obstacles(Controller& c, double t) {
    using Scalar = typename Controller::scalar_type;
    for (std::size_t k = 0; k < sc_.motions.size(); ++k) {
      if (sc_.motions[k].moves()) c.set_obstacle(static_cast<int>(k), sc_.obstacle_at(k, t).template cast<Scalar>());
    }
  }
  bool reject(const cell::Refusal& why) {
    refuse(r_, why);
    return false;
  }

  const Scenario& sc_;
  const RunOptions& o_;
  const NoiseSpec& noise_;
  const SchemeParams<double>& params_;
  const Model& model_;
  Monitor<Model>& m_;
  RunResult& r_;
  cell::CellReference reference_;
};

// The damper mode's premises: a start that keeps d_s, and in discrete time h xi / (d_i' - d_s) <= 1 (the
// margin's recursion; clearance_margin.hpp).
cell::MaybeRefusal damper_refusal(const Scenario& sc, const RunOptions& o, const SchemeParams<double>& params) {
  if (!params.uses_damper()) return std::nullopt;
  cell::CellConfig cell = sc;
  cell.avoidance = params.avoidance;
  if (cell::MaybeRefusal start = cell.clearance_refusal()) return start;
  const DamperParams<double>& p = params.damper;
  const double hk = damper_gain_per_period(p, 1.0 / o.rate_hz);
  if (o.mode == Mode::discrete && hk > 1.0) {
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "xi / (influence_m - safe_m) is %.4g per period at %g Hz, above 1 (the damper would overshoot d_s)",
                  hk, o.rate_hz);
    return cell::Refusal{"damper.xi", buf};
  }
  return std::nullopt;
}

// The damper mode's margin (clearance_margin.hpp) of a discrete run: from the run's largest joint speed
// sum and from the joint velocity limits.
template <typename Model>
void note_clearance_margin(const Scenario& sc, const RunOptions& o, const Model& model, RunResult& r) {
  if (r.avoidance != to_string(AvoidanceMode::damper) || o.mode != Mode::discrete) return;
  double radius = 0;
  for (const auto& ob : sc.obstacles) radius = std::max(radius, ob.radius_m);
  const double turning = turning_radius_m(model, r.damper, radius), h = 1.0 / o.rate_hz;
  double obstacle_speed = 0;
  for (const auto& motion : sc.motions) obstacle_speed = std::max(obstacle_speed, motion.max_speed_mps());
  r.clearance_margin = clearance_margin(r.damper, h, turning, r.max_joint_speed_sum_radps, 0.0, obstacle_speed);
  r.clearance_margin_at_limits =
      clearance_margin(r.damper, h, turning, joint_speed_sum_limit_radps(model), 0.0, obstacle_speed);
}

// The outcome of a run that was not cut short: contact, then the safety distance, then a safe stop.
void classify_outcome(const Scenario& sc, RunResult& r) {
  if (r.outcome != Outcome::ok) return;
  char buf[200];
  if (r.min_distance_m <= contact_distance_m<double>()) {
    r.outcome = Outcome::contact;
    std::snprintf(buf, sizeof buf, "a link touched an obstacle (min d_m = %.4f m)", r.min_distance_m);
    r.reason = buf;
  } else if (!r.collision_intervals_s.empty()) {
    r.outcome = Outcome::safety_violation;
    std::snprintf(buf, sizeof buf,
                  "closer than the safety distance %.3f m (min d_m = %.4f m) first during [%.3f, %.3f] s",
                  sc.safety_distance_m, r.min_distance_m, r.collision_intervals_s[0][0], r.collision_intervals_s[0][1]);
    r.reason = buf;
  } else if (r.bus.safe_stop_at_s >= 0) {
    r.outcome = Outcome::safe_stop;
    std::snprintf(buf, sizeof buf, "the controller left OPERATIONAL (%s, fault %s) at t = %.3f s",
                  r.bus.final_state.c_str(), r.bus.fault_reason.c_str(), r.bus.safe_stop_at_s);
    r.reason = buf;
  }
}

// The cell's inputs: moving obstacles in discrete runs, the planner and the perception on a bus (no faster
// than the loop), their silences with them. nullopt when the run may take them.
cell::MaybeRefusal cell_input_refusal(const Scenario& sc, const RunOptions& o) {
  using cell::Refusal;
  if (sc.has_moving_obstacles() && o.mode != Mode::discrete)
    return Refusal{"obstacles", "a moving obstacle needs --mode discrete"};
  if (sc.setpoint_rate_hz > o.rate_hz) return Refusal{"setpoint_rate_hz", "faster than the control rate (--rate)"};
  if (sc.obstacle_rate_hz > o.rate_hz) return Refusal{"obstacle_rate_hz", "faster than the control rate (--rate)"};
  if (sc.obstacle_rate_hz > 0 && !(sc.setpoint_rate_hz > 0) && o.bus != Bus::direct) {
    return Refusal{
        "obstacle_rate_hz",
        "needs setpoint_rate_hz on a bus (the loop takes its path and its obstacles from the cell together)"};
  }
  if (sc.obstacle_rate_hz > 0) {
    if (cell::MaybeRefusal refusal = sc.unreportable_obstacle_refusal()) return refusal;
  }
  if (o.faults.planner_silent_from_s >= 0 && !(sc.setpoint_rate_hz > 0 && o.bus != Bus::direct)) {
    return Refusal::in_words("--silence", "--silence planner@T: needs the scenario's setpoint_rate_hz and a --bus");
  }
  if (o.faults.perception_silent_from_s >= 0 && !(sc.obstacle_rate_hz > 0 && o.bus != Bus::direct)) {
    return Refusal::in_words("--silence", "--silence perception@T: needs the scenario's obstacle_rate_hz and a --bus");
  }
  return std::nullopt;
}

// A bus run's refusal (nullopt when the cell can go on the bus): the cell's inputs, the discrete mode, a rate
// the arm's message table fits and a silenced joint of the arm.
cell::MaybeRefusal bus_refusal(const Scenario& sc, const RunOptions& o) {
  if (cell::MaybeRefusal inputs = cell_input_refusal(sc, o)) return inputs;
  if (o.bus == Bus::direct) return std::nullopt;
  if (o.mode != Mode::discrete)
    return cell::Refusal::in_words("--mode", "a bus runs the discrete firmware loop; use --mode discrete");
  if (cell::MaybeRefusal rate = sc.bus_rate_refusal(o.rate_hz, "--rate")) return rate;
  for (const auto& [joint, from_s] : o.faults.silences) {
    if (joint < 1 || joint > sc.joints()) {
      return cell::Refusal{"--silence", "joint " + std::to_string(joint) + ", but the arm has " +
                                            std::to_string(sc.joints()) + " joints"};
    }
  }
  return std::nullopt;
}

template <typename Model>
void finish_run(const Scenario& sc, Monitor<Model>& m, RunResult& r) {
  if (r.input_rejected()) return;
  m.finish(r.final_time_s);
  classify_outcome(sc, r);
}

template <typename Model, int TaskDim>
void run_arm(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
             const Model& model, RunResult& r) {
  Monitor<Model> m(r, sc, model, o.record_interval_s);
  m.show_progress(o.progress);
  ArmRun<Model, TaskDim> run(sc, o, noise, params, model, m, r);
  if (o.mode == Mode::discrete) {
    switch (o.scalar) {
      case ScalarKind::double_: run.template discrete<double>(); break;
      case ScalarKind::float_: run.template discrete<float>(); break;
      case ScalarKind::fixed: run.template discrete<Q32>(); break;
      case ScalarKind::count: break;
    }
  } else {
    run.continuous();
  }
  note_clearance_margin(sc, o, model, r);
  finish_run(sc, m, r);
}

// A run over SocketCAN or the loopback bus, for any arm and either task.
template <typename Model, int TaskDim>
void run_on_bus(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                const Model& model, RunResult& r) {
  Monitor<Model> m(r, sc, model, o.record_interval_s);
  m.show_progress(o.progress);
  if (o.bus == Bus::socketcan) {
    run_over_socketcan<Model, TaskDim>(sc, o, noise, params, model, m, r);
  } else {
    switch (o.scalar) {
      case ScalarKind::double_: run_over_loopback<Model, double, TaskDim>(sc, o, noise, params, model, m, r); break;
      case ScalarKind::float_: run_over_loopback<Model, float, TaskDim>(sc, o, noise, params, model, m, r); break;
      case ScalarKind::fixed: run_over_loopback<Model, Q32, TaskDim>(sc, o, noise, params, model, m, r); break;
      case ScalarKind::count: break;
    }
  }
  note_clearance_margin(sc, o, model, r);
  finish_run(sc, m, r);
}

}  // namespace

RunResult run_simulation(const Scenario& sc, const RunOptions& o) {
  RunResult r;
  r.scenario = sc.name;
  r.scheme = ntoa::to_string(o.scheme);
  const NoiseKind noise_kind = o.noise.value_or(sc.default_noise);
  r.noise = to_string(noise_kind);
  r.mode = to_string(o.mode);
  r.scalar = to_string(o.scalar);
  r.robot = sc.robot;
  r.task = cell::to_string(sc.task);
  r.joints = sc.joints();
  r.start_position_m = cell::initial_tool_position_m(sc);
  cell::MaybeRefusal refusal = bus_refusal(sc, o);
  if (o.mode == Mode::continuous && o.scalar != ScalarKind::double_) {
    refusal = cell::Refusal::in_words(
        "--mode", "the continuous mode runs in double only; use the discrete mode for float or fixed");
  }
  if (refusal) {
    refuse(r, *refusal);
    return r;
  }
  const SchemeParams<double> params = resolve_params(sc, o, r);
  if (const cell::MaybeRefusal task = sc.null_space_refusal(params.uses_escape())) {
    refuse(r, *task);
    return r;
  }
  if (const cell::MaybeRefusal clearance = damper_refusal(sc, o, params)) {
    refuse(r, *clearance);
    return r;
  }
  const NoiseSpec noise = sc.noise(noise_kind);
  sc.visit_arm([&](const auto& model) {
    cell::visit_task(sc.task, [&](auto task) {
      using Model = std::decay_t<decltype(model)>;
      constexpr int kTaskDim = decltype(task)::value;
      if (o.bus == Bus::direct) {
        run_arm<Model, kTaskDim>(sc, o, noise, params, model, r);
      } else {
        run_on_bus<Model, kTaskDim>(sc, o, noise, params, model, r);
      }
    });
  });
  return r;
}

}  // namespace ntoa::sim
