// SPDX-License-Identifier: Apache-2.0
// monitor.hpp (simulator internals) - the figures of merit of a run (MAV of e, d_m, collision intervals,
// failure reasons) accumulated over the observed instants, and the sampled time series. Shared by the
// direct runners (simulator.cpp) and the bus runner (bus_run.cpp).
#pragma once

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "ntoa/cell/arm_instances.hpp"  // the arms' controllers, compiled once
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim {

// Accumulates the figures of merit over the observed instants and samples the time series, for an arm of
// model type Model (in double).
template <typename Model>
class Monitor {
 public:
  static constexpr int kJoints = Model::kJoints;
  using Joints = Vector<double, kJoints>;

  Monitor(RunResult& r, const Scenario& sc, const Model& model, double record_interval)
      : r_(r), sc_(sc), model_(model), interval_(record_interval) {}

  // Returns false (and marks the run failed) when the arm left its joint range or the error diverged.
  // After a deliberate stop (SAFE_STOP) the target moves on without the arm: not a divergence.
  void expect_tracking(bool on) { tracking_expected_ = on; }

  template <int TaskDim>
  bool observe(double t, const StepResult<double, kJoints, TaskDim>& s, const Joints& theta) {
    const Vector3<double> desired = sc_.path.position_m(t);
    const double norm = s.error_m.norm();
    Vector3<double> orientation_error = Vector3<double>::Zero();
    if constexpr (TaskDim == kPoseTask) orientation_error = s.orientation_error_rad;
    if (tracking_expected_) {  // tracking figures describe the controlled motion, not the arm at rest after a stop
      r_.mav_error_m = r_.mav_error_m.cwiseMax(s.error_m.cwiseAbs());
      r_.mav_orientation_error_rad = r_.mav_orientation_error_rad.cwiseMax(orientation_error.cwiseAbs());
      r_.max_error_norm_m = std::max(r_.max_error_norm_m, norm);
      r_.final_error_norm_m = norm;
      r_.tracking_until_s = t;
    }
    report_progress(t);
    r_.final_time_s = t;
    ++r_.observations;
    r_.saturated_steps += s.has(StepCondition::velocity_saturated) ? 1 : 0;
    r_.clearance_active_steps += s.has(StepCondition::clearance_active) ? 1 : 0;
    r_.clearance_infeasible_steps += s.has(StepCondition::clearance_infeasible) ? 1 : 0;
    r_.clearance_unsolved_steps += s.has(StepCondition::clearance_unsolved) ? 1 : 0;
    r_.clearance_rows_dropped_steps += s.has(StepCondition::clearance_rows_dropped) ? 1 : 0;
    r_.max_joint_speed_sum_radps = std::max(r_.max_joint_speed_sum_radps, s.qd_radps.cwiseAbs().sum());
    r_.worst_svd_sweeps = std::max(r_.worst_svd_sweeps, s.svd_sweeps);
    const double d = sc_.obstacles.empty() ? std::numeric_limits<double>::infinity() : s.min_distance_m;
    if (d < r_.min_distance_m) r_.nearest_link = s.nearest_link + 1;
    r_.min_distance_m = std::min(r_.min_distance_m, d);
    r_.escape_active_steps += s.escape_points > 0 ? 1 : 0;
    track_collision(t, d < sc_.safety_distance_m);
    // The k-th sample is due at k intervals (not a sum of intervals, whose rounding drifts past a step),
    // within a millionth of an interval.
    if (t >= static_cast<double>(records_) * interval_ - 1e-6 * interval_) {
      r_.samples.push_back({t, s.error_m, desired + s.error_m, desired, d, orientation_error, theta, link_ends(theta)});
      ++records_;
    }
    for (int i = 0; i < kJoints; ++i) {
      const double margin = std::min(theta(i) - model_.joint_min_rad(i), model_.joint_max_rad(i) - theta(i));
      r_.joint_limit_margin_min_rad = std::min(r_.joint_limit_margin_min_rad, margin);
    }
    if (!model_.within_joint_limits(theta)) return fail(t, "a joint left its limits", Outcome::joint_limits);
    if (tracking_expected_ && norm > sc_.divergence_limit_m)
      return fail(t, "error diverged beyond the divergence limit");
    if (tracking_expected_ && orientation_error.norm() > sc_.divergence_limit_rad) {
      return fail(t, "orientation error diverged beyond the divergence limit");
    }
    return true;
  }

  void show_progress(bool on) { progress_ = on; }

  // Ends the run early with `outcome` (unsafe commands: safety_violation, though the run went on).
  bool fail(double t, const std::string& why, Outcome outcome = Outcome::diverged) {
    r_.failed = outcome != Outcome::safety_violation;
    r_.outcome = outcome;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s at t = %.3f s", why.c_str(), t);
    r_.reason = buf;
    return false;
  }

  void finish(double t) { track_collision(t, false); }

 private:
  void report_progress(double t) {
    if (!progress_ || t < next_progress_s_) return;
    std::fprintf(stderr, "ntoa-sim: t = %.1f of %.1f s\n", t, sc_.path.duration_s);
    next_progress_s_ += sc_.path.duration_s / 10;
  }

  std::vector<Vector3<double>> link_ends(const Joints& theta) const {
    ChainPose<double, kJoints> pose;
    forward_kinematics(model_, theta, pose);
    std::vector<Vector3<double>> ends;
    for (std::size_t l = 0; l < static_cast<std::size_t>(model_.link_count()); ++l) {
      const auto seg = link_segment_in_world(pose, model_.links[l]);
      ends.push_back(seg.a_m);
      ends.push_back(seg.b_m);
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
  const Model& model_;
  double interval_;
  long records_ = 0;  // samples recorded
  bool in_collision_ = false;
  bool tracking_expected_ = true;
  bool progress_ = false;
  double next_progress_s_ = 0;
  double start_ = 0;
};

template <typename Scalar, int Joints, int TaskDim>
StepResult<double, Joints, TaskDim> to_double_result(const StepResult<Scalar, Joints, TaskDim>& s) {
  StepResult<double, Joints, TaskDim> d;
  if constexpr (TaskDim == kPoseTask) d.orientation_error_rad = scalar_cast<double>(s.orientation_error_rad);
  d.status = s.status;
  d.qd_radps = scalar_cast<double>(s.qd_radps);
  d.error_m = scalar_cast<double>(s.error_m);
  d.min_distance_m = to_double(s.min_distance_m);
  d.conditions = s.conditions;
  d.svd_sweeps = s.svd_sweeps;
  d.clearance_rows = s.clearance_rows;
  return d;
}

}  // namespace ntoa::sim
