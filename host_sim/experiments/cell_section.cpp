// SPDX-License-Identifier: Apache-2.0
// cell_section.cpp - the reproduction's section of the cell experiments (reproduction.hpp, cell_study.hpp):
// moving obstacles and setpoints over the bus, d(t) per scene in a CSV and a figure, the silent nodes'
// stops in a table, and their checks.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "experiments/reproduction.hpp"
#include "ntoa/sim/cell_study.hpp"
#include "ntoa/sim/report.hpp"

namespace ntoa::sim::reproduction {
namespace {

namespace fs = std::filesystem;

// The cell experiments (cell_study.hpp): per cell scene d(t) of the damper over the bus, MVN and the
// paper's escape in runs/cell_distance.csv and figures/cell_distance.png; the 100 Hz setpoints and the
// silences in a table.
bool write_cell_csv(const std::vector<CellSceneStudy>& scenes, const std::string& path) {
  std::ofstream f(path);
  f << "scene,t_s,damper_m,mvn_m,escape_m\n";
  for (const CellSceneStudy& st : scenes) {
    const std::size_t n = std::min({st.damper.samples.size(), st.mvn.samples.size(), st.escape.samples.size()});
    for (std::size_t i = 0; i < n; ++i) {
      f << st.scenario.name << "," << fmt("%.3f", st.damper.samples[i].t_s) << ","
        << fmt("%.6g", st.damper.samples[i].min_distance_m) << "," << fmt("%.6g", st.mvn.samples[i].min_distance_m)
        << "," << fmt("%.6g", st.escape.samples[i].min_distance_m) << "\n";
    }
  }
  return static_cast<bool>(f);
}

void cell_scene_rows(const std::vector<CellSceneStudy>& scenes, Reproduction& rep) {
  rep.md << "| scene | damper over the bus: min d_m (double / Q31.32) | damper, direct | margin | MVN | the paper's "
            "escape | setpoints / updates taken |\n"
         << "|---|---|---|---|---|---|---|\n";
  for (const CellSceneStudy& st : scenes) {
    const std::string& name = st.scenario.name;
    const double floor = st.scenario.damper.safe_m - st.damper.clearance_margin.margin_m;
    rep.md << "| " << name << " | " << fmt("%.4f", st.damper.min_distance_m) << " / "
           << fmt("%.4f", st.damper_fixed.min_distance_m) << " m | " << fmt("%.4f", st.direct.min_distance_m) << " m | "
           << fmt("%.4f", st.damper.clearance_margin.margin_m) << " m | " << fmt("%.4f", st.mvn.min_distance_m)
           << " m | " << fmt("%.4f", st.escape.min_distance_m) << " m | " << st.damper.bus.setpoints_accepted << " / "
           << st.damper.bus.obstacle_updates_accepted << " |\n";
    for (const RunResult* r : {&st.damper, &st.damper_fixed}) {
      rep.extended_checks.push_back(
          {"cell, " + name + ", " + r->scalar + ": the damper over the bus keeps d_m >= d_s - margin (" +
               fmt("%.4f", r->min_distance_m) + " m >= " + fmt("%.4f", floor) + " m), 0 unsafe, 0 refused",
           r->outcome == Outcome::ok && r->min_distance_m >= floor && r->bus.unsafe_commands == 0 &&
               r->bus.detected_total == 0});
    }
    rep.extended_checks.push_back(
        {"cell, " + name + ": MVN comes below d_s (" + fmt("%.4f", st.mvn.min_distance_m) + " m)",
         st.mvn.min_distance_m < st.scenario.damper.safe_m});
    rep.json["cell_scenes"].push_back({{"scene", name},
                                       {"damper", to_json(st.damper)},
                                       {"damper_fixed", to_json(st.damper_fixed)},
                                       {"direct", to_json(st.direct)},
                                       {"mvn", to_json(st.mvn)},
                                       {"escape", to_json(st.escape)}});
  }
}

void cell_timing_rows(const CellTimingStudy& st, Reproduction& rep) {
  const RunResult &bus = st.setpoints_bus, &direct = st.setpoints_direct;
  double ratio = 0;
  for (int i = 0; i < 3; ++i) ratio = std::max(ratio, bus.mav_error_m(i) / direct.mav_error_m(i));
  rep.md << "\nThe paper's point scene from 100 Hz setpoints over the bus: MAV e " << mav_cells(bus.mav_error_m)
         << " m against " << mav_cells(direct.mav_error_m) << " m for the 1 kHz direct run (" << fmt("%.4f", ratio)
         << "x, target 2x).\n\n"
         << "| node silent from " << fmt("%.1f", CellTimingStudy::kSilentFromS)
         << " s (pa10_moving_point) | stop at | fault | documented window | unsafe commands |\n"
         << "|---|---|---|---|---|\n";
  rep.extended_checks.push_back(
      {"cell: 100 Hz setpoints over the bus track within 2x the 1 kHz direct run's MAV (" + fmt("%.4f", ratio) + "x)",
       bus.outcome == Outcome::ok && ratio <= 2.0});
  const struct {
    const char* node;
    const RunResult& r;
    StopWindow window;
    const char* fault;
  } rows[] = {{"planner", st.planner_silent, st.planner_window, "setpoint_stale"},
              {"perception", st.perception_silent, st.perception_window, "obstacle_stale"}};
  for (const auto& row : rows) {
    const std::string window = fmt("(%.3f, ", row.window.after_s) + fmt("%.3f] s", row.window.until_s);
    rep.md << "| " << row.node << " | " << fmt("%.3f s", row.r.bus.safe_stop_at_s) << " | " << row.r.bus.fault_reason
           << " | " << window << " | " << row.r.bus.unsafe_commands << " |\n";
    rep.extended_checks.push_back(
        {std::string("cell: a silent ") + row.node + " stops the arm (" + row.r.bus.fault_reason + ") at " +
             fmt("%.3f s", row.r.bus.safe_stop_at_s) + ", within " + window + ", 0 unsafe",
         row.r.outcome == Outcome::safe_stop && row.r.bus.fault_reason == row.fault &&
             row.window.contains(row.r.bus.safe_stop_at_s) && row.r.bus.unsafe_commands == 0});
  }
  rep.json["cell_timing"] = {{"setpoints_bus", to_json(bus)},
                             {"setpoints_direct", to_json(direct)},
                             {"mav_ratio", ratio},
                             {"planner_silent", to_json(st.planner_silent)},
                             {"perception_silent", to_json(st.perception_silent)}};
}

}  // namespace

bool cell_section(const std::string& out_dir, Reproduction& rep) {
  if (rep.ex.back().extended == false) return true;
  std::printf("[cell] moving obstacles and setpoints over the bus: %zu scenes, damper / MVN / escape ... ",
              kCellScenarioNames.size());
  std::fflush(stdout);
  std::vector<CellSceneStudy> scenes;
  for (const char* name : kCellScenarioNames) scenes.push_back(run_cell_scene(name, 1e-2));
  const CellTimingStudy timing = run_cell_timing();
  std::printf("done\n");
  const std::string csv = (fs::path(out_dir) / "runs" / "cell_distance.csv").string();
  std::string error;
  if (!write_cell_csv(scenes, csv) ||
      !run_plot_script("plot_cell.py",
                       {"--csv", csv, "--safety", fmt("%g", scenes.front().scenario.damper.safe_m), "--out",
                        (fs::path(out_dir) / "figures" / "cell_distance.png").string()},
                       error)) {
    std::fprintf(stderr, "ntoa-sim: cell experiments: %s\n", error.empty() ? "cannot write the CSV" : error.c_str());
    return false;
  }
  rep.md << "\n## The cell's inputs: moving obstacles and setpoints over the bus (not the paper's)\n\n"
         << "1 kHz discrete; the planner's TASK_SETPOINT and the perception's OBSTACLE_UPDATE frames at 100 Hz over "
            "the loopback bus; "
         << "NTOA kP = kI = 10; d_m measured against the obstacles' true motion. The damper is told each obstacle's "
            "velocity, "
         << "MVN and the escape take the same frames.\n\n";
  rep.json["cell_scenes"] = nlohmann::json::array();
  cell_scene_rows(scenes, rep);
  cell_timing_rows(timing, rep);
  rep.md << "\n![cell distance](figures/cell_distance.png)\n";
  return true;
}

}  // namespace ntoa::sim::reproduction
