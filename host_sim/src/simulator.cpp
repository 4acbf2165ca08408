#include "ntoa/sim/simulator.hpp"

#include <cmath>
#include <cstdio>

#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

namespace ntoa::sim {

const char* to_string(Mode m) { return m == Mode::continuous ? "continuous" : "discrete"; }

const char* to_string(ScalarKind s) {
  switch (s) {
    case ScalarKind::double_: return "double";
    case ScalarKind::float_: return "float";
    case ScalarKind::fixed: return "fixed";
  }
  return "?";
}

bool parse_scalar_kind(const std::string& text, ScalarKind& out) {
  for (ScalarKind k : {ScalarKind::double_, ScalarKind::float_, ScalarKind::fixed}) {
    if (text == to_string(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

double theorem4_bound(double kp, double ki, double max_abs_noise) {
  const double disc = kp * kp - 4.0 * ki;
  if (!(disc > 0.0)) return -1.0;
  return 2.0 * std::sqrt(3.0 / disc) * max_abs_noise;
}

namespace {

using Controller = NtoaController<double, 7, 4, kMaxObstacles>;

SchemeParams<double> scheme_params(const Scenario& sc, const RunOptions& o, double& kp, double& ki, double& kappa) {
  kp = o.kp >= 0 ? o.kp : sc.kp;
  ki = o.ki >= 0 ? o.ki : sc.ki;
  kappa = o.kappa >= 0 ? o.kappa : sc.kappa;
  switch (o.scheme) {
    case SchemeKind::mvn: kp = ki = kappa = 0; break;
    case SchemeKind::lee_buss: kp = ki = 0; break;
    case SchemeKind::ntoa: break;
  }
  return SchemeParams<double>::ntoa(kp, ki, kappa, sc.escape);
}

// Accumulates the figures of merit over the observed instants and samples the time series.
class Monitor {
 public:
  Monitor(RunResult& r, const Scenario& sc, const RobotModel<double, 7, 4>& model, double record_interval)
      : r_(r), sc_(sc), model_(model), interval_(record_interval) {}

  // Returns false (and marks the run failed) when the arm left its joint range or the error diverged.
  bool observe(double t, const StepResult<double, 7>& s, const Vector<double, 7>& theta) {
    const Vector3<double> desired = sc_.path.position_m(t);
    r_.mav_error_m = r_.mav_error_m.cwiseMax(s.error_m.cwiseAbs());
    const double norm = s.error_m.norm();
    r_.max_error_norm_m = std::max(r_.max_error_norm_m, norm);
    r_.final_error_norm_m = norm;
    r_.final_time_s = t;
    r_.saturated_steps += s.saturated ? 1 : 0;
    r_.worst_svd_sweeps = std::max(r_.worst_svd_sweeps, s.svd_sweeps);
    const double d = sc_.obstacles.empty() ? 1e30 : s.min_distance_m;
    r_.min_distance_m = std::min(r_.min_distance_m, d);
    track_collision(t, d < sc_.safety_distance_m);
    if (t >= next_record_ - 1e-12) {
      r_.samples.push_back({t, s.error_m, desired + s.error_m, desired, d, theta, link_ends(theta)});
      next_record_ += interval_;
    }
    if (!model_.within_joint_limits(theta)) return fail(t, "a joint left its limits");
    if (norm > sc_.divergence_limit_m) return fail(t, "error diverged beyond the divergence limit");
    return true;
  }

  bool fail(double t, const std::string& why) {
    r_.failed = true;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s at t = %.3f s", why.c_str(), t);
    r_.reason = buf;
    return false;
  }

  void finish(double t) { track_collision(t, false); }

 private:
  std::array<Vector3<double>, 8> link_ends(const Vector<double, 7>& theta) const {
    ChainPose<double, 7> pose;
    forward_kinematics(model_, theta, pose);
    std::array<Vector3<double>, 8> ends;
    for (std::size_t l = 0; l < 4; ++l) {
      const auto seg = link_segment_in_world(pose, model_.links[l]);
      ends[2 * l] = seg.a_m;
      ends[2 * l + 1] = seg.b_m;
    }
    return ends;
  }

  void track_collision(double t, bool colliding) {
    if (colliding && !in_collision_) start_ = t;
    if (!colliding && in_collision_) r_.collision_intervals_s.push_back({start_, t});
    in_collision_ = colliding;
  }

  RunResult& r_;
  const Scenario& sc_;
  const RobotModel<double, 7, 4>& model_;
  double interval_;
  double next_record_ = 0;
  bool in_collision_ = false;
  double start_ = 0;
};

StepInput<double, 7> input_at(const Scenario& sc, const NoiseSpec& noise, double t, const Vector<double, 7>& theta) {
  return {theta, sc.path.position_m(t), sc.path.velocity_mps(t), noise.at(t)};
}

void run_continuous(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, Controller& c, Monitor& m,
                    RunResult& r) {
  using State = Vector<double, 10>;  // theta (7), int e (3)
  State x = State::Zero();
  x.head<7>() = sc.theta0_rad;
  const auto rhs = [&](double t, const State& xs, State& dx) {
    const auto s = c.evaluate(input_at(sc, noise, t, xs.head<7>()), xs.tail<3>());
    if (s.status == StepStatus::invalid_input) return false;
    dx.head<7>() = s.qd_radps;
    dx.tail<3>() = s.error_m;
    return true;
  };
  const auto observe = [&](double t, const State& xs) {
    return m.observe(t, c.evaluate(input_at(sc, noise, t, xs.head<7>()), xs.tail<3>()), xs.head<7>());
  };
  observe(0.0, x);
  IntegratorStats stats;
  const bool ok = integrate_dopri5<10>(rhs, observe, 0.0, sc.path.duration_s, x, o.integrator, stats);
  if (!ok && !r.failed) m.fail(r.final_time_s, "the integrator failed (step size underflow or invalid state)");
  r.steps = stats.accepted;
  r.evaluations = stats.evaluations + stats.accepted + 1;
}

template <typename Scalar>
StepResult<double, 7> to_double_result(const StepResult<Scalar, 7>& s) {
  StepResult<double, 7> d;
  d.status = s.status;
  d.qd_radps = scalar_cast<double>(s.qd_radps);
  d.error_m = scalar_cast<double>(s.error_m);
  d.min_distance_m = to_double(s.min_distance_m);
  d.saturated = s.saturated;
  d.svd_sweeps = s.svd_sweeps;
  d.arithmetic_saturated = s.arithmetic_saturated;
  return d;
}

// The firmware loop as deployed, in the controller's own scalar type; the plant stays in double.
template <typename Scalar>
void run_discrete(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                  Monitor& m, RunResult& r) {
  NtoaController<Scalar, 7, 4, kMaxObstacles> c;
  ObstacleSet<Scalar, kMaxObstacles> obstacles;
  for (const auto& ob : sc.obstacles) obstacles.add(ob.template cast<Scalar>());
  const ConfigStatus cs = c.configure(sc.robot_model().template cast<Scalar>(), params.template cast<Scalar>(), obstacles);
  if (cs != ConfigStatus::ok) {
    m.fail(0.0, std::string("controller configuration rejected: ") + ntoa::to_string(cs));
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
    r.arithmetic_saturated = r.arithmetic_saturated || s.arithmetic_saturated;
    if (!m.observe(t, s, theta)) break;
    theta += h * s.qd_radps;  // zero-order hold on an integrator: exact
    r.steps = k + 1;
  }
  r.evaluations = r.steps;
}

}  // namespace

RunResult run_simulation(const Scenario& sc, const RunOptions& o) {
  RunResult r;
  r.scenario = sc.name;
  r.scheme = ntoa::to_string(o.scheme);
  r.noise = to_string(o.noise);
  r.mode = to_string(o.mode);
  r.scalar = to_string(o.scalar);
  if (o.mode == Mode::continuous && o.scalar != ScalarKind::double_) {
    r.failed = true;
    r.reason = "the continuous mode runs in double only; use the discrete mode for float or fixed";
    return r;
  }
  SchemeParams<double> params = scheme_params(sc, o, r.kp, r.ki, r.kappa);
  r.applied_kp = r.kp;
  r.applied_ki = r.ki;
  if (o.mode == Mode::discrete && r.kp * (1.0 / o.rate_hz) >= 1.0) {
    // Beyond h kP = 1 forward Euler oscillates (and diverges past 2): use the pole-matched equivalent.
    const PidGains g = pole_matched_discrete_gains(r.kp, r.ki, 1.0 / o.rate_hz);
    params.kp = r.applied_kp = g.kp;
    params.ki = r.applied_ki = g.ki;
    r.gains_mapped = true;
  }
  const RobotModel<double, 7, 4> model = sc.robot_model();
  Monitor m(r, sc, model, o.record_interval_s);
  const NoiseSpec noise = sc.noise(o.noise);
  if (o.mode == Mode::discrete) {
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
      r.reason = std::string("controller configuration rejected: ") + ntoa::to_string(cs);
      return r;
    }
    run_continuous(sc, o, noise, c, m, r);
  }
  m.finish(r.final_time_s);
  return r;
}

}  // namespace ntoa::sim
