// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/cell_study.hpp - the cell experiments, as `reproduce --extended` reports them and
// unit.CellBus judges them: each cell scene (scenario.hpp, kCellScenarioNames) run by NTOA in the damper
// mode over the loopback bus (the planner's setpoints and the perception's updates as frames) in double and
// Q31.32, by the same in double without the bus (the harness moves the obstacles exactly), and by MVN and by
// NTOA with the paper's escape over the bus; the paper's point scene tracked from 100 Hz setpoints over the
// bus against its 1 kHz direct run; the planner and the perception silenced, with the windows in which the
// staleness policy (app::CellPolicy's defaults) must stop the arm.
#pragma once

#include <string>

#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim {

struct CellSceneStudy {
  Scenario scenario;
  RunResult damper, damper_fixed, direct, mvn, escape;
};

// The runs of one cell scene, discrete at 1 kHz, sampled every `record_interval_s`.
CellSceneStudy run_cell_scene(const std::string& name, double record_interval_s = 1e-3);

struct StopWindow {
  double after_s = 0, until_s = 0;  // a stop is in time when after_s < t <= until_s
  bool contains(double t_s) const { return t_s > after_s && t_s <= until_s; }
};

struct CellTimingStudy {
  static constexpr double kSilentFromS = 3.0;
  RunResult setpoints_bus, setpoints_direct;    // the paper's point scene (escape, no joint limits)
  RunResult planner_silent, perception_silent;  // pa10_moving_point, silent from kSilentFromS
  // The planner's newest knot was sent within one planner period before kSilentFromS, its lead ahead
  // (cell_nodes.hpp: three planner periods): the loop must stop in the first cycle setpoint_timeout past it. The perception's last update was measured within one update
  // period before kSilentFromS: the loop must stop in the first cycle obstacle_timeout past it.
  StopWindow planner_window, perception_window;
};

CellTimingStudy run_cell_timing();

}  // namespace ntoa::sim
