// SPDX-License-Identifier: Apache-2.0
// extended_section.cpp - the reproduction's extended runs (reproduction.hpp): other arms and the pose task,
// MVN against NTOA at every noise, and the paper's scenes in the damper mode, with their checks.
#include "experiments/reproduction.hpp"

namespace ntoa::sim::reproduction {
namespace {

// The damper runs of the paper's scenes: d_m >= d_s - margin, no infeasible or unsolved step.
void damper_scene_checks(Reproduction& rep) {
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    if (rep.ex[i].avoidance != AvoidanceMode::damper) continue;
    const RunResult& r = rep.runs[i];
    const double floor = r.damper.safe_m - r.clearance_margin.margin_m;
    rep.extended_checks.push_back({"damper keeps d_m >= d_s - margin: " + rep.ex[i].id + " (min d_m " +
                                       fmt("%.6f", r.min_distance_m) + " m, margin " +
                                       fmt("%.1e", r.clearance_margin.margin_m) + " m, MAV e " +
                                       fmt("%.2e", r.mav_error_m.maxCoeff()) + " m)",
                                   !r.failed && r.clearance_margin.valid && r.min_distance_m >= floor &&
                                       r.clearance_infeasible_steps == 0 && r.clearance_unsolved_steps == 0});
  }
}

}  // namespace

// The extended runs' table and checks: for each scene MVN comes closer than the safety distance at zero
// noise, and NTOA keeps it (outcome ok) at every noise.
void extended_section(Reproduction& rep) {
  if (rep.ex.back().extended == false) return;
  rep.md
      << "\n## Extended experiments: other arms and the pose task (not the paper's)\n\n"
      << "Discrete 1 kHz, double. kP = kI = 10 at zero noise, 1e3 under noise (pole-matched; the pose task's "
         "rotational "
         "gains equal them); the noise of eq. (7) acts on the position rows.\n\n"
      << "| run | max MAV e (m) | max MAV e_o (rad) | final abs e | min d_m | outcome |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    if (!rep.ex[i].extended) continue;
    const RunResult& r = rep.runs[i];
    rep.md << "| " << rep.ex[i].id << " | " << fmt("%.3e", r.mav_error_m.maxCoeff()) << " | "
           << (r.task == "pose" ? fmt("%.3e", r.mav_orientation_error_rad.maxCoeff()) : std::string("-")) << " | "
           << fmt("%.2e", r.final_error_norm_m) << " | " << fmt("%.4f", r.min_distance_m) << " | "
           << to_string(r.outcome) << (r.outcome == Outcome::ok ? "" : ": " + r.reason) << " |\n";
  }
  for (const char* scene_name : kExtendedScenarioNames) {
    const std::string name = scene_name;
    const double safety = scene_of(name).safety_distance_m;
    const RunResult* mvn = rep.run(name + "_mvn_zero_discrete");
    rep.extended_checks.push_back({"MVN comes within " + fmt("%.2f", safety) + " m: " + name + " (min d_m " +
                                       fmt("%.4f", mvn->min_distance_m) + " m)",
                                   mvn->outcome == Outcome::safety_violation});
    for (const char* noise : {"zero_discrete_k10", "constant_discrete_k1000", "time-varying_discrete_k1000"}) {
      const RunResult* r = rep.run(name + "_ntoa_" + noise);
      rep.extended_checks.push_back({"NTOA keeps d_m > " + fmt("%.2f", safety) + " m: " + name + ", " + noise +
                                         " (min d_m " + fmt("%.4f", r->min_distance_m) + " m, outcome " +
                                         to_string(r->outcome) + ")",
                                     r->outcome == Outcome::ok && r->min_distance_m > safety});
    }
  }
  damper_scene_checks(rep);
}

}  // namespace ntoa::sim::reproduction
