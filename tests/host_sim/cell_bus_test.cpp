// The cell's inputs over the loopback bus (issue 20): the simulator's planner and perception send
// TASK_SETPOINT and OBSTACLE_UPDATE frames, the firmware loop tracks the interpolated setpoints and
// avoids the tracked obstacles; the truth observer measures d_m against the obstacles' true motion.
#include <cstdio>
#include <string>

#include "ntoa/sim/simulator.hpp"
#include "run_compare.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa::sim;
using ntoa::ScalarKind;

Scenario scene(const std::string& file) {
  Scenario sc;
  std::string error;
  if (!load_scenario_file(NTOA_SOURCE_DIR "/tests/host_sim/scenarios/" + file, sc, error)) FAIL(error.c_str());
  return sc;
}

RunResult cell_run(const Scenario& sc, Bus bus, ntoa::SchemeKind scheme = ntoa::SchemeKind::ntoa, bool damper = true,
              ScalarKind scalar = ScalarKind::double_, const FaultSpec& faults = {}) {
  RunOptions o = ntoa::test::discrete_options(bus, scalar, faults);
  o.scheme = scheme;
  o.avoidance = damper ? ntoa::AvoidanceMode::damper : ntoa::AvoidanceMode::escape;
  return run_simulation(sc, o);
}

}  // namespace

TEST_GROUP(CellBus){};

// A point moving into the tool at 0.3 m/s (PA10, Panda) and a sphere crossing the PA10's circle at 0.1 m/s:
// with the damper, told each obstacle's position and velocity by the perception at 100 Hz and its path by
// the planner at 100 Hz, NTOA keeps d_m >= d_s - margin (in fact >= d_s), in double and in Q31.32; MVN and
// the paper's escape, which do not know the motion, come within 6 mm (or touch).
TEST(CellBus, TheDamperKeepsMovingObstaclesOutWhereMvnAndTheEscapeDoNot) {
  for (const char* file : {"pa10_moving_point.json", "pa10_crossing_sphere.json", "panda_moving_point.json"}) {
    const Scenario sc = scene(file);
    const RunResult damper = cell_run(sc, Bus::loopback);
    const RunResult fixed = cell_run(sc, Bus::loopback, ntoa::SchemeKind::ntoa, true, ScalarKind::fixed);
    const RunResult direct = cell_run(sc, Bus::direct);
    const RunResult mvn = cell_run(sc, Bus::loopback, ntoa::SchemeKind::mvn, false);
    const RunResult escape = cell_run(sc, Bus::loopback, ntoa::SchemeKind::ntoa, false);
    std::printf("\n  %s: d_m damper %.4f m (Q31.32 %.4f, direct %.4f; margin %.4f m), MVN %.4f m, escape %.4f m, %ld setpoints, %ld updates",
                file, damper.min_distance_m, fixed.min_distance_m, direct.min_distance_m, damper.clearance_margin.margin_m,
                mvn.min_distance_m, escape.min_distance_m, damper.bus.setpoints_accepted, damper.bus.obstacle_updates_accepted);
    for (const RunResult* r : {&damper, &fixed}) {
      CHECK_TRUE(r->outcome == Outcome::ok);
      CHECK(r->min_distance_m >= sc.damper.safe_m - r->clearance_margin.margin_m);
      CHECK(r->min_distance_m >= sc.safety_distance_m);
      LONGS_EQUAL(0, r->bus.unsafe_commands);
      LONGS_EQUAL(0, r->bus.detected_total);
    }
    CHECK(direct.min_distance_m >= sc.safety_distance_m);
    CHECK(mvn.min_distance_m < 0.006);
    CHECK(escape.min_distance_m < 0.006);
    CHECK(damper.bus.setpoints_accepted >= 999);
    CHECK(damper.bus.obstacle_updates_accepted >= 1000);
  }
}

// The paper's point scene with the path from 100 Hz setpoints over the bus tracks within twice the error of
// the direct run at 1 kHz (per axis, MAV).
TEST(CellBus, SetpointsAt100HzTrackWithinTwiceTheDirectRunsError) {
  Scenario sc;
  std::string error;
  CHECK_TRUE(parse_scenario(R"({"extends": "point", "joint_limits": false, "setpoint_rate_hz": 100})", "point_setpoints", sc, error));
  const RunResult bus = cell_run(sc, Bus::loopback, ntoa::SchemeKind::ntoa, false);
  Scenario direct_sc = sc;
  direct_sc.setpoint_rate_hz = 0;
  const RunResult direct = cell_run(direct_sc, Bus::direct, ntoa::SchemeKind::ntoa, false);
  std::printf("\n  MAV e over the bus from 100 Hz setpoints [%.4e %.4e %.4e] m, direct at 1 kHz [%.4e %.4e %.4e] m", bus.mav_error_m(0),
              bus.mav_error_m(1), bus.mav_error_m(2), direct.mav_error_m(0), direct.mav_error_m(1), direct.mav_error_m(2));
  CHECK_TRUE(bus.outcome == Outcome::ok);
  for (int i = 0; i < 3; ++i) CHECK(bus.mav_error_m(i) <= 2 * direct.mav_error_m(i));
  LONGS_EQUAL(1000, bus.bus.setpoints_accepted);
}

// Planner silent from 3 s: the reference holds (brakes to rest) after its newest knot, one planner period
// ahead, and 500 ms after that knot the loop latches SAFE_STOP (setpoint_stale). Perception silent from 3 s:
// 300 ms after its last update the loop latches SAFE_STOP (obstacle_stale). No unsafe command either way.
TEST(CellBus, ASilentPlannerOrPerceptionStopsTheArmAtTheDocumentedTime) {
  const Scenario sc = scene("pa10_moving_point.json");
  const double h = 1e-3, planner_period = 0.01, update_period = 0.01;
  FaultSpec planner;
  planner.planner_silent_from_s = 3.0;
  const RunResult p = cell_run(sc, Bus::loopback, ntoa::SchemeKind::ntoa, true, ScalarKind::double_, planner);
  FaultSpec perception;
  perception.perception_silent_from_s = 3.0;
  const RunResult q = cell_run(sc, Bus::loopback, ntoa::SchemeKind::ntoa, true, ScalarKind::double_, perception);
  std::printf("\n  planner silent from 3 s: SAFE_STOP (%s) at %.3f s; perception silent from 3 s: SAFE_STOP (%s) at %.3f s", p.bus.fault_reason.c_str(),
              p.bus.safe_stop_at_s, q.bus.fault_reason.c_str(), q.bus.safe_stop_at_s);
  STRCMP_EQUAL("setpoint_stale", p.bus.fault_reason.c_str());
  // The newest knot: sent before 3 s, one planner period ahead; the stop in the first cycle 500 ms past it.
  CHECK(p.bus.safe_stop_at_s > 3.0 + 0.5 && p.bus.safe_stop_at_s <= 3.0 + planner_period + 0.5 + h + 1e-9);
  STRCMP_EQUAL("obstacle_stale", q.bus.fault_reason.c_str());
  CHECK(q.bus.safe_stop_at_s > 3.0 - update_period + 0.3 && q.bus.safe_stop_at_s <= 3.0 + 0.3 + h + 1e-9);
  LONGS_EQUAL(0, p.bus.unsafe_commands);
  LONGS_EQUAL(0, q.bus.unsafe_commands);
  CHECK_TRUE(p.outcome == Outcome::safe_stop && q.outcome == Outcome::safe_stop);
}
