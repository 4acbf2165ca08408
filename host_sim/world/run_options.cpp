// SPDX-License-Identifier: Apache-2.0
// run_options.cpp - what a run is before it runs (simulator.hpp): the names of its modes, buses and outcomes,
// the limits it is refused by, and the scheme parameters its options and scenario resolve to. Apart from the
// run code, so that the scenario fuzzer links the parser and these without the simulator's runs.
#include <cstdio>

#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim {

const char* to_string(Mode m) { return enum_name(m, kModeNames); }

const char* to_string(Bus b) { return enum_name(b, kBusNames); }

const char* to_string(Outcome o) { return enum_name(o, kOutcomeNames); }

cell::MaybeRefusal check_run_limits(const Scenario& sc, const RunOptions& o) {
  char buf[200];
  const double duration = sc.path.duration_s;
  if (duration > kMaxDurationS) {
    std::snprintf(buf, sizeof buf, "%g s exceeds the limit of %g s", duration, kMaxDurationS);
    return cell::Refusal{"path.duration_s", buf};
  }
  // At least one recorded interval and one control period: a shorter run would report no samples at all.
  if (duration < o.record_interval_s) {
    std::snprintf(buf, sizeof buf, "%g s is shorter than the recording interval of %g s", duration,
                  o.record_interval_s);
    return cell::Refusal{"path.duration_s", buf};
  }
  if (o.mode == Mode::discrete && duration * o.rate_hz < 1.0) {
    std::snprintf(buf, sizeof buf, "%g s is shorter than one control period (%g s at --rate %g)", duration,
                  1.0 / o.rate_hz, o.rate_hz);
    return cell::Refusal{"path.duration_s", buf};
  }
  if (o.mode == Mode::discrete) {
    if (o.rate_hz < 1.0 || o.rate_hz > kMaxRateHz) {
      std::snprintf(buf, sizeof buf, "%g Hz is outside [1, %g] Hz", o.rate_hz, kMaxRateHz);
      return cell::Refusal{"--rate", buf};
    }
    if (duration * o.rate_hz > kMaxSteps) {
      std::snprintf(buf, sizeof buf, "%g s at %g Hz is %.3g steps, over the limit of %.3g", duration, o.rate_hz,
                    duration * o.rate_hz, kMaxSteps);
      return cell::Refusal{"--rate", buf};
    }
  }
  // The recording interval is no option of ntoa-sim's: the path's duration is what a user shortens.
  if (duration / o.record_interval_s > kMaxSamples) {
    std::snprintf(buf, sizeof buf, "the run would record %.3g samples, over the limit of %.3g",
                  duration / o.record_interval_s, kMaxSamples);
    return cell::Refusal::in_words("path.duration_s", buf);
  }
  return std::nullopt;
}

SchemeParams<double> resolve_params(const Scenario& sc, const RunOptions& o, RunResult& r) {
  SchemeParams<double> params = SchemeParams<double>::of_kind(
      o.scheme, o.kp >= 0 ? o.kp : sc.kp, o.ki >= 0 ? o.ki : sc.ki, o.kappa >= 0 ? o.kappa : sc.kappa, sc.escape);
  params.keep_joint_limits =
      o.joint_limits == JointLimits::scenario ? sc.keep_joint_limits : o.joint_limits == JointLimits::on;
  params.avoidance = o.avoidance.value_or(sc.avoidance);
  params.damper = sc.damper;
  r.avoidance = to_string(params.avoidance);
  r.damper = params.damper;
  r.kp = params.kp;
  r.ki = params.ki;
  r.kappa = params.kappa;
  r.joint_limits = params.keep_joint_limits;
  if (o.mode == Mode::discrete) {
    r.gains_mapped = map_gains_to_sampled_loop(params.kp, params.ki, 1.0 / o.rate_hz);
    map_gains_to_sampled_loop(params.kp_rotation, params.ki_rotation, 1.0 / o.rate_hz);  // a pose task's rows
  }
  r.applied_kp = params.kp;
  r.applied_ki = params.ki;
  return params;
}

}  // namespace ntoa::sim
