// SPDX-License-Identifier: Apache-2.0
// ntoa-controller's parts (main.cpp: the command line; controller_run.hpp: the cycles, instantiated for 6, 7
// and 8 joints in controller_run.cpp): the options, the stop request and the one-line errors.
#pragma once

#include <atomic>
#include <string>

#include "ntoa/cell/cell_config.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/scalar/scalar_kind.hpp"

namespace ntoa::controller {

// The fastest loop this program runs: a 100 us period (the timing report counts whole microseconds).
constexpr double kMaxRateHz = 10000.0;

struct Options {
  std::string can, scenario, report;
  SchemeKind scheme = SchemeKind::ntoa;
  ScalarKind scalar = ScalarKind::double_;
  double rate_hz = 1000.0;
  double window_us = -1, budget_us = -1, linger_s = 1.0,
         wait_drives_s = 10.0;  // window, budget: 60 %, 30 % of the period
  double lockstep_timeout_s = 0.5;
  int realtime = 0;
  bool filter = false, lockstep = false;
  // --inputs bus: the path from the planner's TASK_SETPOINT frames and every obstacle of the scenario (its
  // slot: shape and start) from the perception's OBSTACLE_UPDATE frames (app::CellInputs).
  std::string inputs = "scenario";
  bool bus_inputs = false;
};

// Set by SIGINT / SIGTERM: the loop stops at a cycle boundary.
extern std::atomic<bool> g_stop;

// "ntoa-controller: MESSAGE" on stderr; returns the bad-input exit status 2.
int usage_error(const std::string& message);

// Runs the cell's arm (cell::ArmModel of `Joints`, the model visit_arm gives) in opt.scalar; returns the exit status.
template <int Joints>
int run_arm(const Options& opt, const cell::CellConfig& sc, const cell::ArmModel<Joints>& model);

}  // namespace ntoa::controller
