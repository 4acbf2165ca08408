#include "ntoa/sim/simulator.hpp"

#include <cmath>
#include <cstdio>

#include "ntoa/enum_names.hpp"
#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "bus/bus_run.hpp"
#include "world/monitor.hpp"

namespace ntoa::sim {

const char* to_string(Mode m) { return enum_name(m, kModeNames); }

const char* to_string(Bus b) { return enum_name(b, kBusNames); }


const char* to_string(Outcome o) { return enum_name(o, kOutcomeNames); }

std::string check_run_limits(const Scenario& sc, const RunOptions& o) {
  char buf[200];
  const double duration = sc.path.duration_s;
  if (duration > kMaxDurationS) {
    std::snprintf(buf, sizeof buf, "path.duration_s: %g s exceeds the limit of %g s", duration, kMaxDurationS);
    return buf;
  }
  if (o.mode == Mode::discrete) {
    if (o.rate_hz < 1.0 || o.rate_hz > kMaxRateHz) {
      std::snprintf(buf, sizeof buf, "--rate: %g Hz is outside [1, %g] Hz", o.rate_hz, kMaxRateHz);
      return buf;
    }
    if (duration * o.rate_hz > kMaxSteps) {
      std::snprintf(buf, sizeof buf, "--rate: %g s at %g Hz is %.3g steps, over the limit of %.3g", duration, o.rate_hz,
                    duration * o.rate_hz, kMaxSteps);
      return buf;
    }
  }
  if (duration / o.record_interval_s > kMaxSamples) {
    std::snprintf(buf, sizeof buf, "the run would record %.3g samples, over the limit of %.3g", duration / o.record_interval_s,
                  kMaxSamples);
    return buf;
  }
  return "";
}

SchemeParams<double> resolve_params(const Scenario& sc, const RunOptions& o, RunResult& r) {
  SchemeParams<double> params = SchemeParams<double>::of_kind(o.scheme, o.kp >= 0 ? o.kp : sc.kp, o.ki >= 0 ? o.ki : sc.ki,
                                                              o.kappa >= 0 ? o.kappa : sc.kappa, sc.escape);
  params.keep_joint_limits = o.joint_limits == JointLimits::scenario ? sc.keep_joint_limits : o.joint_limits == JointLimits::on;
  r.kp = params.kp;
  r.ki = params.ki;
  r.kappa = params.kappa;
  r.joint_limits = params.keep_joint_limits;
  if (o.mode == Mode::discrete) r.gains_mapped = map_gains_to_sampled_loop(params.kp, params.ki, 1.0 / o.rate_hz);
  r.applied_kp = params.kp;
  r.applied_ki = params.ki;
  return params;
}

double theorem4_bound(double kp, double ki, double max_abs_noise) {
  const double disc = kp * kp - 4.0 * ki;
  if (!(disc > 0.0)) return -1.0;
  return 2.0 * std::sqrt(3.0 / disc) * max_abs_noise;
}

namespace {

using Controller = NtoaController<RobotModel<double, 7, 4>, kMaxObstacles>;

StepInput<double, 7> input_at(const Scenario& sc, const NoiseSpec& noise, double t, const Vector<double, 7>& theta) {
  return {theta, sc.path.position_m(t), sc.path.velocity_mps(t), noise.at(t)};
}

void run_continuous(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, Controller& c, Monitor& m,
                    RunResult& r) {
  using State = Vector<double, 10>;  // theta (7), int e (3)
  State x = State::Zero();
  x.head<7>() = sc.theta0_rad;
  const auto rhs = [&](double t, const State& xs, State& dx) {
    const auto s = c.evaluate_warm(input_at(sc, noise, t, xs.head<7>()), xs.tail<3>());
    if (s.status == StepStatus::invalid_input) return false;
    dx.head<7>() = s.qd_radps;
    dx.tail<3>() = s.error_m;
    return true;
  };
  const auto observe = [&](double t, const State& xs) {
    return m.observe(t, c.evaluate_warm(input_at(sc, noise, t, xs.head<7>()), xs.tail<3>()), xs.head<7>());
  };
  observe(0.0, x);
  IntegratorStats stats;
  const bool ok = integrate_dopri5<10>(rhs, observe, 0.0, sc.path.duration_s, x, o.integrator, stats);
  if (!ok && !r.failed) m.fail(r.final_time_s, "the integrator failed (step size underflow, more than 1e7 steps, or invalid state)");
  r.steps = stats.accepted;
  r.evaluations = stats.evaluations + stats.accepted + 1;
}

// The firmware loop as deployed, in the controller's own scalar type; the plant stays in double.
template <typename Scalar>
void run_discrete(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                  Monitor& m, RunResult& r) {
  NtoaController<RobotModel<Scalar, 7, 4>, kMaxObstacles> c;
  ObstacleSet<Scalar, kMaxObstacles> obstacles;
  for (const auto& ob : sc.obstacles) obstacles.add(ob.template cast<Scalar>());
  const ConfigStatus cs = c.configure(sc.robot_model().template cast<Scalar>(), params.template cast<Scalar>(), obstacles);
  if (cs != ConfigStatus::ok) {
    m.fail(0.0, std::string("controller configuration rejected: ") + ntoa::to_string(cs));
    r.input_rejected = true;
    return;
  }
  const double h = 1.0 / o.rate_hz;
  const Scalar h_scalar = ScalarTraits<Scalar>::from_double(h);
  const long steps = std::lround(sc.path.duration_s * o.rate_hz);
  Vector<double, 7> theta = sc.theta0_rad;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const StepInput<double, 7> in = input_at(sc, noise, t, theta);
    const StepInput<Scalar, 7> in_s{scalar_cast<Scalar>(in.theta_rad), scalar_cast<Scalar>(in.desired_position_m),
                                    scalar_cast<Scalar>(in.desired_velocity_mps), scalar_cast<Scalar>(in.realisation_error_mps)};
    const StepResult<double, 7> s = to_double_result(c.step(in_s, h_scalar));
    if (s.status == StepStatus::invalid_input) {
      m.fail(t, "the controller refused its input");
      break;
    }
    r.arithmetic_saturated = r.arithmetic_saturated || s.has(StepCondition::arithmetic_saturated);
    if (!m.observe(t, s, theta)) break;
    theta += h * s.qd_radps;  // zero-order hold on an integrator: exact
    r.steps = k + 1;
  }
  r.evaluations = r.steps;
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
    std::snprintf(buf, sizeof buf, "closer than the safety distance %.3f m (min d_m = %.4f m) first during [%.3f, %.3f] s",
                  sc.safety_distance_m, r.min_distance_m, r.collision_intervals_s[0][0], r.collision_intervals_s[0][1]);
    r.reason = buf;
  } else if (r.bus.safe_stop_at_s >= 0) {
    r.outcome = Outcome::safe_stop;
    std::snprintf(buf, sizeof buf, "the controller left OPERATIONAL (%s, fault %s) at t = %.3f s", r.bus.final_state.c_str(),
                  r.bus.fault_reason.c_str(), r.bus.safe_stop_at_s);
    r.reason = buf;
  }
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
  if (o.mode == Mode::continuous && o.scalar != ScalarKind::double_) {
    r.failed = true;
    r.outcome = Outcome::diverged;
    r.input_rejected = true;
    r.reason = "the continuous mode runs in double only; use the discrete mode for float or fixed";
    return r;
  }
  const SchemeParams<double> params = resolve_params(sc, o, r);
  const RobotModel<double, 7, 4> model = sc.robot_model();
  Monitor m(r, sc, model, o.record_interval_s);
  m.show_progress(o.progress);
  const NoiseSpec noise = sc.noise(noise_kind);
  if (o.bus != Bus::direct && o.mode != Mode::discrete) {
    r.failed = true;
    r.outcome = Outcome::diverged;
    r.input_rejected = true;
    r.reason = "a bus runs the discrete firmware loop; use --mode discrete";
    return r;
  }
  if (o.bus == Bus::socketcan) {
    run_over_socketcan(sc, o, noise, params, m, r);
  } else if (o.bus == Bus::loopback) {
    switch (o.scalar) {
      case ScalarKind::double_: run_over_loopback<double>(sc, o, noise, params, m, r); break;
      case ScalarKind::float_: run_over_loopback<float>(sc, o, noise, params, m, r); break;
      case ScalarKind::fixed: run_over_loopback<Q32>(sc, o, noise, params, m, r); break;
    }
  } else if (o.mode == Mode::discrete) {
    switch (o.scalar) {
      case ScalarKind::double_: run_discrete<double>(sc, o, noise, params, m, r); break;
      case ScalarKind::float_: run_discrete<float>(sc, o, noise, params, m, r); break;
      case ScalarKind::fixed: run_discrete<Q32>(sc, o, noise, params, m, r); break;
    }
  } else {
    ObstacleSet<double, kMaxObstacles> obstacles;
    for (const auto& ob : sc.obstacles) obstacles.add(ob);
    Controller c;
    const ConfigStatus cs = c.configure(model, params, obstacles);
    if (cs != ConfigStatus::ok) {
      r.failed = true;
      r.outcome = Outcome::diverged;
      r.input_rejected = true;
      r.reason = std::string("controller configuration rejected: ") + ntoa::to_string(cs);
      return r;
    }
    run_continuous(sc, o, noise, c, m, r);
  }
  m.finish(r.final_time_s);
  classify_outcome(sc, r);
  return r;
}

}  // namespace ntoa::sim
