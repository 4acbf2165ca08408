// SPDX-License-Identifier: Apache-2.0
// cell_study.cpp - the cell experiments' runs (cell_study.hpp): each cell scene in the damper mode over the bus
// and direct, by MVN and with the escape; tracking from 100 Hz setpoints; a planner and a perception falling silent.
#include "ntoa/sim/cell_study.hpp"

#include <stdexcept>

#include "bus/cell_nodes.hpp"
#include "ntoa/app/cell_inputs.hpp"

namespace ntoa::sim {
namespace {

constexpr double kRateHz = 1000.0;

RunResult cell_run(const Scenario& sc, Bus bus, SchemeKind scheme, AvoidanceMode avoidance, ScalarKind scalar,
                   double record_interval_s, const FaultSpec& faults = {}) {
  RunOptions o;
  o.mode = Mode::discrete;
  o.rate_hz = kRateHz;
  o.bus = bus;
  o.scalar = scalar;
  o.scheme = scheme;
  o.avoidance = avoidance;
  o.faults = faults;
  o.record_interval_s = record_interval_s;
  return run_simulation(sc, o);
}

Scenario named_cell_scene(const std::string& name) {
  Scenario sc;
  if (!cell_scenario(name, sc)) throw std::logic_error("no cell scene " + name);
  return sc;
}

}  // namespace

CellSceneStudy run_cell_scene(const std::string& name, double record_interval_s) {
  CellSceneStudy st;
  st.scenario = named_cell_scene(name);
  const Scenario& sc = st.scenario;
  const auto damper = AvoidanceMode::damper, escape = AvoidanceMode::escape;
  st.damper = cell_run(sc, Bus::loopback, SchemeKind::ntoa, damper, ScalarKind::double_, record_interval_s);
  st.damper_fixed = cell_run(sc, Bus::loopback, SchemeKind::ntoa, damper, ScalarKind::fixed, record_interval_s);
  st.direct = cell_run(sc, Bus::direct, SchemeKind::ntoa, damper, ScalarKind::double_, record_interval_s);
  st.mvn = cell_run(sc, Bus::loopback, SchemeKind::mvn, escape, ScalarKind::double_, record_interval_s);
  st.escape = cell_run(sc, Bus::loopback, SchemeKind::ntoa, escape, ScalarKind::double_, record_interval_s);
  return st;
}

CellTimingStudy run_cell_timing() {
  CellTimingStudy st;
  Scenario point;
  std::string error;
  if (!parse_scenario(R"({"extends": "point", "joint_limits": false, "setpoint_rate_hz": 100})", "point_setpoints",
                      point, error)) {
    throw std::logic_error(error);
  }
  const auto escape = AvoidanceMode::escape, damper = AvoidanceMode::damper;
  st.setpoints_bus = cell_run(point, Bus::loopback, SchemeKind::ntoa, escape, ScalarKind::double_, 1e-3);
  Scenario direct = point;
  direct.setpoint_rate_hz = 0;
  st.setpoints_direct = cell_run(direct, Bus::direct, SchemeKind::ntoa, escape, ScalarKind::double_, 1e-3);

  const Scenario moving = named_cell_scene("pa10_moving_point");
  FaultSpec planner, perception;
  planner.planner_silent_from_s = perception.perception_silent_from_s = CellTimingStudy::kSilentFromS;
  st.planner_silent = cell_run(moving, Bus::loopback, SchemeKind::ntoa, damper, ScalarKind::double_, 1e-2, planner);
  st.perception_silent =
      cell_run(moving, Bus::loopback, SchemeKind::ntoa, damper, ScalarKind::double_, 1e-2, perception);

  const app::CellPolicy<double> policy{};
  const double h = 1.0 / kRateHz, t = CellTimingStudy::kSilentFromS;
  const double planner_period = 1.0 / moving.setpoint_rate_hz, update_period = 1.0 / moving.obstacle_rate_hz;
  const double setpoint_timeout = policy.setpoint_timeout_us * 1e-6,
               obstacle_timeout = policy.obstacle_timeout_us * 1e-6;
  const double lead = static_cast<double>(kPlannerLeadPeriods) * planner_period;
  st.planner_window = {t + lead - planner_period + setpoint_timeout, t + lead + setpoint_timeout + h + 1e-9};
  st.perception_window = {t - update_period + obstacle_timeout, t + obstacle_timeout + h + 1e-9};
  return st;
}

}  // namespace ntoa::sim
