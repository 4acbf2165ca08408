// SPDX-License-Identifier: Apache-2.0
// report.cpp - what a run leaves behind (report.hpp): the JSON summary with the damper's and the bus's figures,
// the CSV time series, and figures drawn by the matplotlib scripts beside the executable, run as a child process.
#include "ntoa/sim/report.hpp"

#include <algorithm>
#include <cmath>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace ntoa::sim {

std::array<double, 3> percentiles(std::vector<double> v) {
  if (v.empty()) return {0, 0, 0};
  std::sort(v.begin(), v.end());
  const auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
  };
  return {rank(0.50), rank(0.99), v.back()};
}

namespace {
nlohmann::json distribution_json(const std::vector<double>& v, double budget_us) {
  const auto p = percentiles(v);
  long misses = 0;
  for (double x : v) misses += budget_us > 0 && x > budget_us ? 1 : 0;
  return {{"samples", v.size()}, {"p50_us", p[0]},         {"p99_us", p[1]},
          {"max_us", p[2]},      {"budget_us", budget_us}, {"over_budget", misses}};
}

// The damper mode's figures: its parameters, verdicts and margins (none for the escape).
void add_damper_json(const RunResult& r, nlohmann::json& j) {
  j["avoidance"] = r.avoidance;
  j["escape_active_steps"] = r.escape_active_steps;
  if (r.avoidance != "damper") return;
  j["damper"] = {{"xi", r.damper.gain_xi}, {"influence_m", r.damper.influence_m}, {"safe_m", r.damper.safe_m}};
  j["clearance_active_steps"] = r.clearance_active_steps;
  j["clearance_infeasible_steps"] = r.clearance_infeasible_steps;
  j["clearance_unsolved_steps"] = r.clearance_unsolved_steps;
  j["clearance_rows_dropped_steps"] = r.clearance_rows_dropped_steps;
  j["max_joint_speed_sum_radps"] = r.max_joint_speed_sum_radps;
  // Discrete runs: d >= safe_m - margin (the run's joint speeds; at the limits: a priori). Continuous runs:
  // null (in continuous time d >= safe_m itself).
  const bool discrete = r.mode == "discrete";
  j["clearance_margin_m"] = discrete ? nlohmann::json(r.clearance_margin.margin_m) : nlohmann::json(nullptr);
  j["clearance_margin_at_limits_m"] =
      discrete ? nlohmann::json(r.clearance_margin_at_limits.margin_m) : nlohmann::json(nullptr);
}
// The bus run's figures: faults injected and detected, the controller's end state, the cell's inputs, timing.
void add_bus_json(const BusReport& b, nlohmann::json& j) {
  j["bus"] = b.kind;
  if (!b.used) return;
  j["faults_injected"] = b.injected;
  j["faults_injected"]["total"] = b.injected_total;
  j["faults_detected"] = b.detected;
  j["faults_detected"]["total"] = b.detected_total;
  j["safe_stop_at_s"] = b.safe_stop_at_s >= 0 ? nlohmann::json(b.safe_stop_at_s) : nlohmann::json(nullptr);
  j["unsafe_commands"] = b.unsafe_commands;
  j["commands_sent"] = b.commands;
  j["frames_sent"] = b.frames_sent;
  j["queue_overflows"] = b.queue_overflows;
  j["controller_final_state"] = b.final_state;
  j["controller_fault"] = b.fault_reason;
  if (b.setpoints_sent >= 0) {
    j["cell_inputs"] = {{"setpoints_sent", b.setpoints_sent}, {"obstacle_updates_sent", b.obstacle_updates_sent}};
    if (b.setpoints_accepted >= 0) {
      j["cell_inputs"]["setpoints_accepted"] = b.setpoints_accepted;
      j["cell_inputs"]["obstacle_updates_accepted"] = b.obstacle_updates_accepted;
    }
  }
  if (b.kind == "loopback") {
    j["timing"] = {{"overruns", b.overruns},
                   {"late_cycles", b.late_cycles},
                   {"worst_compute_us", b.worst_compute_us},
                   {"clock", "simulated (the loopback run is deterministic; wall-clock timing is the vcan suite's)"}};
  } else {
    // Kernel receive timestamps: SYNC-to-SYNC jitter against the period, and the controller's response.
    std::vector<double> jitter;
    for (double p : b.sync_period_us) jitter.push_back(std::abs(p - b.period_us));
    j["timing"] = {{"clock", "kernel receive timestamps (SO_TIMESTAMP)"},
                   {"period_us", b.period_us},
                   {"sync_period", distribution_json(b.sync_period_us, 0)},
                   {"sync_jitter", distribution_json(jitter, 0.1 * b.period_us)},
                   {"sync_to_command_latency", distribution_json(b.response_latency_us, b.latency_budget_us)},
                   {"commands_missing_their_period", b.late_commands}};
    if (!b.open_error.empty()) j["open_error"] = b.open_error;
  }
}
}  // namespace

nlohmann::json to_json(const RunResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["scheme"] = r.scheme;
  j["noise"] = r.noise;
  j["mode"] = r.mode;
  j["scalar"] = r.scalar;
  j["robot"] = r.robot;
  j["joints"] = r.joints;
  j["task"] = r.task;
  j["start_position_m"] = {r.start_position_m(0), r.start_position_m(1), r.start_position_m(2)};
  j["arithmetic_saturated"] = r.arithmetic_saturated;
  j["kp"] = r.kp;
  j["ki"] = r.ki;
  j["kappa"] = r.kappa;
  j["joint_limits"] = r.joint_limits;
  add_damper_json(r, j);
  j["applied_kp"] = r.applied_kp;
  j["applied_ki"] = r.applied_ki;
  j["gains_mapped"] = r.gains_mapped;
  j["mav_error_m"] = {r.mav_error_m(0), r.mav_error_m(1), r.mav_error_m(2)};
  if (r.task == "pose") {
    const Vector3<double>& eo = r.mav_orientation_error_rad;
    j["mav_orientation_error_rad"] = {eo(0), eo(1), eo(2)};
  }
  j["max_error_norm_m"] = r.max_error_norm_m;
  j["final_error_norm_m"] = r.final_error_norm_m;
  j["joint_limit_margin_min_rad"] = r.joint_limit_margin_min_rad;  // negative: a joint left its range
  j["min_distance_m"] = std::isfinite(r.min_distance_m) ? nlohmann::json(r.min_distance_m)
                                                        : nlohmann::json(nullptr);  // null: no obstacle
  j["nearest_link"] = r.nearest_link > 0 ? nlohmann::json(r.nearest_link) : nlohmann::json(nullptr);
  j["collision_intervals_s"] = nlohmann::json::array();
  for (const auto& iv : r.collision_intervals_s) j["collision_intervals_s"].push_back({iv[0], iv[1]});
  j["final_time_s"] = r.final_time_s;
  j["tracking_statistics_span_s"] = {0.0, r.tracking_until_s};  // what mav_error_m, max and final |e| cover
  j["outcome"] = to_string(r.outcome);
  j["aborted"] = r.failed;
  if (r.outcome != Outcome::ok) j["reason"] = r.reason;
  j["steps"] = r.steps;
  j["evaluations"] = r.evaluations;
  j["observations"] = r.observations;
  j["saturated_steps"] = r.saturated_steps;
  j["worst_svd_sweeps"] = r.worst_svd_sweeps;
  add_bus_json(r.bus, j);
  return j;
}

nlohmann::json obstacles_json(const Scenario& s) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& o : s.obstacles) {
    nlohmann::json edges = nlohmann::json::array();
    for (int e = 0; e < o.edge_count; ++e) {
      const auto& edge = o.edges[static_cast<std::size_t>(e)];
      edges.push_back({{edge.a_m(0), edge.a_m(1), edge.a_m(2)}, {edge.b_m(0), edge.b_m(1), edge.b_m(2)}});
    }
    list.push_back({{"kind", to_string(o.kind)}, {"edges", edges}, {"radius_m", o.radius_m}});
  }
  return list;
}

bool write_csv(const RunResult& r, const std::string& path, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = "cannot write CSV file '" + path + "'";
    return false;
  }
  const bool pose = r.task == "pose";
  const std::size_t links = r.samples.empty() ? 0 : r.samples[0].link_ends_m.size() / 2;
  std::fprintf(f, "t_s,e_x_m,e_y_m,e_z_m,x_m,y_m,z_m,xd_m,yd_m,zd_m,d_m");
  for (int i = 1; i <= r.joints; ++i) std::fprintf(f, ",theta%d_rad", i);
  for (std::size_t l = 1; l <= links; ++l) {
    for (const char* end : {"a", "b"})
      std::fprintf(f, ",link%zu%s_x_m,link%zu%s_y_m,link%zu%s_z_m", l, end, l, end, l, end);
  }
  if (pose) std::fprintf(f, ",eo_x_rad,eo_y_rad,eo_z_rad");
  std::fprintf(f, "\n");
  for (const Sample& s : r.samples) {
    std::fprintf(f, "%.6f,%.9e,%.9e,%.9e,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", s.t_s, s.error_m(0), s.error_m(1),
                 s.error_m(2), s.position_m(0), s.position_m(1), s.position_m(2), s.desired_m(0), s.desired_m(1),
                 s.desired_m(2), s.min_distance_m);
    for (Eigen::Index i = 0; i < s.theta_rad.size(); ++i) std::fprintf(f, ",%.9f", s.theta_rad(i));
    for (const auto& p : s.link_ends_m) std::fprintf(f, ",%.6f,%.6f,%.6f", p(0), p(1), p(2));
    if (pose)
      std::fprintf(f, ",%.9e,%.9e,%.9e", s.orientation_error_rad(0), s.orientation_error_rad(1),
                   s.orientation_error_rad(2));
    std::fprintf(f, "\n");
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) error = "error while writing CSV file '" + path + "'";
  return ok;
}

namespace {
std::string executable_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.find_last_of('/'));
}
}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& error) {
  const std::string path = executable_dir() + "/plot/" + script;
  // Debian's interpreter, where python3-matplotlib lives, even when another python3 comes first in PATH.
  const std::string python = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  // No shell between us and the script: paths go through as they are, whatever characters they hold.
  std::vector<std::string> words{python, path};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  const bool ran = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) == 0 &&
                   waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ran) {
    error = "plotting failed (" + script + "); is python3-matplotlib installed? (scripts/setup.sh)";
    return false;
  }
  return true;
}

}  // namespace ntoa::sim
