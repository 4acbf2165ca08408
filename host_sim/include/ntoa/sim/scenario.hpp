// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/scenario.hpp - a simulation scene: the cell (robot, initial joints, desired circle, obstacles,
// escape parameters, gains: ntoa/cell/cell_config.hpp) and the world's part, the noise presets of the paper's
// section 4 and the limits the run is judged by. Built-in `point` and `window`, or a JSON file (schema in
// docs/scenarios.md), validated field by field with one-line errors.
#pragma once

#include <array>
#include <string>

#include "ntoa/cell/cell_config.hpp"
#include "ntoa/sim/noise.hpp"

namespace ntoa::sim {

using cell::kMaxDurationS;
using cell::kMaxObstacles;

struct Scenario : cell::CellConfig {
  double safety_distance_m = 0.05;
  double divergence_limit_m = 0.1;    // |e| beyond this ends a run as failed ("error diverged")
  double divergence_limit_rad = 0.1;  // the same for a pose task's |e_o|
  // The planner's and the perception's rates in bus runs: 0 = the harness hands the loop its
  // reference (and moves its obstacles) directly; else TASK_SETPOINT frames at 50 .. 100 Hz and
  // OBSTACLE_UPDATE frames at 10 .. 100 Hz per obstacle, at most 100 updates/s in all (the bus budget).
  double setpoint_rate_hz = 0;
  double obstacle_rate_hz = 0;
  NoiseKind default_noise = NoiseKind::zero;  // the noise a run gets without --noise (the file's noise block)
  NoiseSpec constant_noise;                   // presets the --noise option selects
  NoiseSpec time_varying_noise;
  NoiseSpec random_noise;

  NoiseSpec noise(NoiseKind kind) const;
};

// Built-in scenes; false for an unknown name.
bool builtin_scenario(const std::string& name, Scenario& out);

// The scenes of `reproduce --extended` beyond the paper: the Panda's pose task past a point and
// through a window, the UR5e's position task past an obstacle at its elbow; each obstacle where MVN's arm
// passes within 0.05 m. `ntoa-sim run --scenario NAME` takes them too. False for another name.
inline constexpr std::array<const char*, 3> kExtendedScenarioNames{
    {"panda_pose_point", "panda_pose_window", "ur5e_position_elbow"}};
bool extended_scenario(const std::string& name, Scenario& out);

// The cell scenes of `reproduce --extended` (cell_config.hpp: cell::cell_scene_text). False for another name.
inline constexpr const auto& kCellScenarioNames = cell::kCellSceneNames;
bool cell_scenario(const std::string& name, Scenario& out);

// Reads a JSON scenario file. On failure returns false and a one-line message naming the problem.
bool load_scenario_file(const std::string& path, Scenario& out, std::string& error);
// The same from the file's text (`name` labels the messages); the fuzzer's entry point.
bool parse_scenario(const std::string& text, const std::string& name, Scenario& out, std::string& error);

// `point`, `window`, an extended or a cell scene, or a file path.
bool resolve_scenario(const std::string& name_or_path, Scenario& out, std::string& error);

}  // namespace ntoa::sim
