// SPDX-License-Identifier: Apache-2.0
// clearance_section.cpp - the reproduction's clearance family section (reproduction.hpp): the study's runs
// (clearance_study.hpp) per arm and noise in a table, a CSV and a figure, the placements as scenario
// obstacles, and the damper's checks.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "experiments/clearance_study.hpp"
#include "experiments/reproduction.hpp"
#include "ntoa/sim/report.hpp"

namespace ntoa::sim::reproduction {
namespace {

namespace fs = std::filesystem;

// The clearance family (clearance_study.hpp): per arm and noise, how often the paper's escape comes below d_s,
// whether the damper keeps d_s minus its margin in every run it finds feasible, and what each costs in
// tracking; a CSV and a figure of every placement.
constexpr std::uint64_t kClearanceSeed = 19;
constexpr int kClearancePlacementsPerArm = 50;

struct FamilyCell {
  int runs = 0, escape_below = 0, damper_below_margin = 0, damper_infeasible = 0, failed = 0, vacuous_margin = 0;
  double escape_min = 1e9, damper_slack_min = 1e9, margin_max = 0, escape_mav_max = 0, damper_mav_max = 0;
  double escape_mav_sum = 0, damper_mav_sum = 0;
};

FamilyCell family_cell(const ClearanceStudy& st, const std::string& arm, std::size_t noise) {
  FamilyCell c;
  const double ds = st.safety_distance_m;
  for (const StudyPlacement& p : st.kept) {
    if (p.arm != arm) continue;
    const StudyRun &e = p.escape[noise], &d = p.damper[noise];
    ++c.runs;
    c.failed += (e.failed || d.failed) ? 1 : 0;
    c.escape_below += e.min_distance_m < ds ? 1 : 0;
    c.escape_min = std::min(c.escape_min, e.min_distance_m);
    c.escape_mav_max = std::max(c.escape_mav_max, e.mav_error_m);
    c.escape_mav_sum += e.mav_error_m;
    c.damper_mav_sum += d.mav_error_m;
    c.damper_mav_max = std::max(c.damper_mav_max, d.mav_error_m);
    if (d.infeasible_steps > 0 || d.unsolved_steps > 0 || d.failed) {
      ++c.damper_infeasible;
      continue;
    }
    c.damper_below_margin += d.min_distance_m < ds - d.margin_m ? 1 : 0;
    c.damper_slack_min = std::min(c.damper_slack_min, d.min_distance_m - ds);
    c.margin_max = std::max(c.margin_max, d.margin_m);
    c.vacuous_margin += d.margin_m >= ds ? 1 : 0;
  }
  return c;
}

bool write_family_csv(const ClearanceStudy& st, const std::string& path) {
  std::ofstream f(path);
  f << "arm,shape,noise,mvn_d_m,escape_d_m,damper_d_m,damper_margin_m,damper_infeasible_steps,damper_unsolved_steps,"
       "damper_rows_dropped_steps,escape_mav_m,damper_mav_m\n";
  for (const StudyPlacement& p : st.kept) {
    for (std::size_t k = 0; k < kStudyNoises.size(); ++k) {
      f << p.arm << "," << p.shape << "," << to_string(kStudyNoises[k]) << "," << fmt("%.6g", p.mvn_min_distance_m)
        << "," << fmt("%.6g", p.escape[k].min_distance_m) << "," << fmt("%.6g", p.damper[k].min_distance_m) << ","
        << fmt("%.3g", p.damper[k].margin_m) << "," << p.damper[k].infeasible_steps << "," << p.damper[k].unsolved_steps
        << "," << p.damper[k].dropped_row_steps << "," << fmt("%.4g", p.escape[k].mav_error_m) << ","
        << fmt("%.4g", p.damper[k].mav_error_m) << "\n";
    }
  }
  return static_cast<bool>(f);
}

// Each kept placement's obstacle as a scenario file's obstacle (docs/scenarios.md): a run of one of them
// is `ntoa-sim run` of a scene with that obstacle.
nlohmann::json scenario_obstacle(const Obstacle<double>& o) {
  const auto v = [](const Vector3<double>& x) { return nlohmann::json::array({x(0), x(1), x(2)}); };
  const auto& e = o.edges;
  if (o.kind == ObstacleKind::point) return {{"type", "point"}, {"position_m", v(e[0].a_m)}};
  if (o.kind == ObstacleKind::segment) return {{"type", "segment"}, {"a_m", v(e[0].a_m)}, {"b_m", v(e[0].b_m)}};
  return {{"type", "window"}, {"corners_m", {v(e[0].a_m), v(e[1].a_m), v(e[2].a_m), v(e[3].a_m)}}};
}

bool write_family_obstacles(const ClearanceStudy& st, const std::string& path) {
  nlohmann::json list = nlohmann::json::array();
  for (const StudyPlacement& p : st.kept)
    list.push_back({{"arm", p.arm}, {"shape", p.shape}, {"obstacle", scenario_obstacle(p.obstacle)}});
  std::ofstream f(path);
  f << list.dump(1) << "\n";
  return static_cast<bool>(f);
}

}  // namespace

bool clearance_section(const std::string& out_dir, Reproduction& rep) {
  if (rep.ex.back().extended == false) return true;
  const ClearanceStudy st = run_clearance_study(kClearanceSeed, kClearancePlacementsPerArm);
  const std::string csv = (fs::path(out_dir) / "runs" / "clearance_family.csv").string();
  std::string error;
  if (!write_family_csv(st, csv) ||
      !write_family_obstacles(st, (fs::path(out_dir) / "runs" / "clearance_family_obstacles.json").string()) ||
      !run_plot_script("plot_clearance.py",
                       {"--csv", csv, "--safety", fmt("%g", st.safety_distance_m), "--out",
                        (fs::path(out_dir) / "figures" / "clearance_family.png").string()},
                       error)) {
    std::fprintf(stderr, "ntoa-sim: clearance family: %s\n", error.empty() ? "cannot write the CSV" : error.c_str());
    return false;
  }
  rep.md << "\n## Guaranteed clearance: the damper beside the escape over random obstacles (not the paper's)\n\n"
         << st.kept.size() << " placements kept of " << st.candidates << " candidates (seed " << st.seed << "; "
         << st.cleared_by_mvn << " discarded because MVN clears them, " << st.start_too_close
         << " because the start is within 0.06 m). NTOA kP = kI = 1e3, "
         << "1 kHz discrete, double; escape: the paper's d1, d2, v0, kappa; damper: xi 0.5 m/s, d_i' 0.20 m, d_s 0.05 "
            "m. The noise "
         << "of eq. (7) enters v_task (the paper's model), inside the command the damper constrains. Feasible: no "
         << "`clearance_infeasible` or `clearance_unsolved` step, not cut short. A margin >= d_s (from a run's largest "
            "joint speeds) is a "
         << "valid bound that says nothing; such runs are counted.\n\n"
         << "| arm | noise | runs | escape below d_s | escape min d_m | damper feasible runs below d_s - margin | "
            "damper runs infeasible or cut short "
            "| damper min d_m - d_s | largest margin | margins >= d_s | mean / max MAV e, escape | mean / max MAV e, "
            "damper |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int below = 0, feasible = 0, kept = static_cast<int>(st.kept.size());
  for (const char* arm : {"pa10", "panda"}) {
    for (std::size_t k = 0; k < kStudyNoises.size(); ++k) {
      const FamilyCell c = family_cell(st, arm, k);
      below += c.damper_below_margin;
      feasible += c.runs - c.damper_infeasible;
      rep.md << "| " << arm << " | " << to_string(kStudyNoises[k]) << " | " << c.runs << " | " << c.escape_below << " ("
             << fmt("%.0f", 100.0 * c.escape_below / std::max(c.runs, 1)) << " %) | " << fmt("%.4f", c.escape_min)
             << " | " << c.damper_below_margin << " | " << c.damper_infeasible << " | "
             << fmt("%.2e", c.damper_slack_min) << " | " << fmt("%.1e", c.margin_max) << " | " << c.vacuous_margin
             << " | " << fmt("%.2e", c.escape_mav_sum / std::max(c.runs, 1)) << " / " << fmt("%.2e", c.escape_mav_max)
             << " | " << fmt("%.2e", c.damper_mav_sum / std::max(c.runs, 1)) << " / " << fmt("%.2e", c.damper_mav_max)
             << " |\n";
    }
  }
  rep.md << "\n![clearance family](figures/clearance_family.png)\n";
  rep.extended_checks.push_back(
      {"clearance family: at least 100 placements kept (" + std::to_string(kept) + ")", kept >= 100});
  rep.extended_checks.push_back({"damper keeps d_m >= d_s - margin in every feasible run (" + std::to_string(feasible) +
                                     " runs, " + std::to_string(below) + " below)",
                                 below == 0 && feasible > 0});
  rep.json["clearance_family"] = {{"seed", st.seed},
                                  {"kept", kept},
                                  {"candidates", st.candidates},
                                  {"feasible_damper_runs", feasible},
                                  {"damper_runs_below_margin", below}};
  return true;
}

}  // namespace ntoa::sim::reproduction
