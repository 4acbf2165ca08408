// ntoa/sim/joint_integrator.hpp - the simplest plant: joint positions integrated from the commanded joint
// velocities held constant over one control period (zero-order hold), theta <- theta + h qd.
#pragma once

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/sim/circle_path.hpp"

namespace ntoa::sim {

struct RunSummary {
  Vector3<double> mav_error_m = Vector3<double>::Zero();  // max |e_X|, |e_Y|, |e_Z|
  double min_distance_m = 1e30;
  double safety_violation_s = 0;  // time with d_m below the safety distance
  int steps = 0;
  int saturated_steps = 0;
  int rank_deficient_steps = 0;
  int worst_svd_sweeps = 0;
  bool failed = false;  // an invalid step or a non-finite state ended the run early
};

// Runs `controller` (any scalar) along `path` for its whole duration at `rate_hz`, on a joint integrator
// in double, starting from theta0. Reports the paper's figures: MAV of e and the minimum distance d_m.
template <typename Controller>
RunSummary run_discrete(Controller& controller, const CirclePath& path, const Vector<double, 7>& theta0,
                        double rate_hz, double safety_distance_m = 0.05) {
  using Scalar = typename Controller::scalar_type;
  const double h = 1.0 / rate_hz;
  const int steps = static_cast<int>(std::lround(path.duration_s * rate_hz));
  Vector<double, 7> theta = theta0;
  RunSummary out;
  controller.reset();
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    const StepInput<Scalar, 7> in{theta.cast<Scalar>(), path.position_m(t).cast<Scalar>(),
                                  path.velocity_mps(t).cast<Scalar>(), Vector3<Scalar>::Zero()};
    const auto r = controller.step(in, ScalarTraits<Scalar>::from_double(h));
    if (r.status == StepStatus::invalid_input) {
      out.failed = true;
      break;
    }
    const Vector3<double> e = r.error_m.template cast<double>();
    out.mav_error_m = out.mav_error_m.cwiseMax(e.cwiseAbs());
    const double d = to_double(r.min_distance_m);
    out.min_distance_m = std::min(out.min_distance_m, d);
    if (d < safety_distance_m) out.safety_violation_s += h;
    out.saturated_steps += r.saturated ? 1 : 0;
    out.rank_deficient_steps += r.status == StepStatus::rank_deficient ? 1 : 0;
    out.worst_svd_sweeps = std::max(out.worst_svd_sweeps, r.svd_sweeps);
    ++out.steps;
    theta += h * r.qd_radps.template cast<double>();
  }
  return out;
}

}  // namespace ntoa::sim
