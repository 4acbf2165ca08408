// SPDX-License-Identifier: Apache-2.0
// The cell's inputs over the loopback bus: the simulator's planner and perception send
// TASK_SETPOINT and OBSTACLE_UPDATE frames, the firmware loop tracks the interpolated setpoints and
// avoids the tracked obstacles; the truth observer measures d_m against the obstacles' true motion. The
// runs are the cell study's (ntoa/sim/cell_study.hpp), which `reproduce --extended` reports.
#include <algorithm>
#include <cstdio>

#include "ntoa/sim/cell_study.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::sim;

TEST_GROUP(CellBus){};

// A point moving into the tool at 0.3 m/s and a sphere crossing the circle at 0.1 m/s, PA10 and Panda:
// with the damper, told each obstacle's position and velocity by the perception at 100 Hz and its path by
// the planner at 100 Hz, NTOA keeps d_m >= d_s - margin (in fact >= d_s), in double and in Q31.32; MVN and
// the paper's escape, which do not know the motion, come within 6 mm (or touch).
TEST(CellBus, TheDamperKeepsMovingObstaclesOutWhereMvnAndTheEscapeDoNot) {
  for (const char* name : kCellScenarioNames) {
    const CellSceneStudy st = run_cell_scene(name);
    const Scenario& sc = st.scenario;
    std::printf(
        "\n  %s: d_m damper %.4f m (Q31.32 %.4f, direct %.4f; margin %.4f m), MVN %.4f m, escape %.4f m, %ld "
        "setpoints, %ld updates",
        name, st.damper.min_distance_m, st.damper_fixed.min_distance_m, st.direct.min_distance_m,
        st.damper.clearance_margin.margin_m, st.mvn.min_distance_m, st.escape.min_distance_m,
        st.damper.bus.setpoints_accepted, st.damper.bus.obstacle_updates_accepted);
    for (const RunResult* r : {&st.damper, &st.damper_fixed}) {
      CHECK_TRUE(r->outcome == Outcome::ok);
      CHECK(r->min_distance_m >= sc.damper.safe_m - r->clearance_margin.margin_m);
      CHECK(r->min_distance_m >= sc.safety_distance_m);
      LONGS_EQUAL(0, r->bus.unsafe_commands);
      LONGS_EQUAL(0, r->bus.detected_total);
    }
    CHECK(st.direct.min_distance_m >= sc.safety_distance_m);
    CHECK(st.mvn.min_distance_m < 0.006);
    CHECK(st.escape.min_distance_m < 0.006);
    CHECK(st.damper.bus.setpoints_accepted >= 999);
    CHECK(st.damper.bus.obstacle_updates_accepted >= 1000);
  }
}

// The paper's point scene with the path from 100 Hz setpoints over the bus tracks within twice the error of
// the direct run at 1 kHz (per axis, MAV). Planner silent from 3 s: the reference holds (brakes to rest)
// after its newest knot and 500 ms after that knot the loop latches SAFE_STOP (setpoint_stale). Perception
// silent from 3 s: 300 ms after its last update the loop latches SAFE_STOP (obstacle_stale). No unsafe
// command either way.
TEST(CellBus, SetpointsAt100HzTrackAndASilentNodeStopsTheArmAtTheDocumentedTime) {
  const CellTimingStudy st = run_cell_timing();
  const RunResult &bus = st.setpoints_bus, &direct = st.setpoints_direct, &p = st.planner_silent,
                  &q = st.perception_silent;
  std::printf("\n  MAV e over the bus from 100 Hz setpoints [%.4e %.4e %.4e] m, direct at 1 kHz [%.4e %.4e %.4e] m",
              bus.mav_error_m(0), bus.mav_error_m(1), bus.mav_error_m(2), direct.mav_error_m(0), direct.mav_error_m(1),
              direct.mav_error_m(2));
  CHECK_TRUE(bus.outcome == Outcome::ok);
  for (int i = 0; i < 3; ++i) CHECK(bus.mav_error_m(i) <= 2 * direct.mav_error_m(i));
  LONGS_EQUAL(1000, bus.bus.setpoints_accepted);

  std::printf(
      "\n  planner silent from 3 s: SAFE_STOP (%s) at %.3f s; perception silent from 3 s: SAFE_STOP (%s) at %.3f s",
      p.bus.fault_reason.c_str(), p.bus.safe_stop_at_s, q.bus.fault_reason.c_str(), q.bus.safe_stop_at_s);
  STRCMP_EQUAL("setpoint_stale", p.bus.fault_reason.c_str());
  CHECK(st.planner_window.contains(p.bus.safe_stop_at_s));
  STRCMP_EQUAL("obstacle_stale", q.bus.fault_reason.c_str());
  CHECK(st.perception_window.contains(q.bus.safe_stop_at_s));
  LONGS_EQUAL(0, p.bus.unsafe_commands);
  LONGS_EQUAL(0, q.bus.unsafe_commands);
  CHECK_TRUE(p.outcome == Outcome::safe_stop && q.outcome == Outcome::safe_stop);
}

// The fault options act on the planner's and the perception's streams as on the drives': every corrupted
// cell frame is refused as wrong_crc and every duplicate as repeated (counted by the loop, against what
// the injector did). With 2 % of the cell's frames dropped, corrupted, delayed, duplicated and reordered
// (--fault-streams cell) the damper keeps the moving point out to the end of the path. With every stream
// faulted (0.1 % each) the clearance holds while the loop is OPERATIONAL: a loop that stops on stale
// joints leaves a standing arm, which a point that moves on can reach (docs/protocol.md).
RunResult cell_faults_run(FaultStreams streams, double p) {
  Scenario sc;
  CHECK_TRUE(cell_scenario("pa10_moving_point", sc));
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::loopback;
  o.faults.drop = o.faults.corrupt = o.faults.delay = o.faults.duplicate = o.faults.reorder = p;
  o.faults.streams = streams;
  o.faults.seed = 20;
  return run_simulation(sc, o);
}

double min_distance_until_m(const RunResult& r, double stop_s) {
  double d = 1e9;
  for (const Sample& x : r.samples) {
    if (x.t_s < stop_s) d = std::min(d, x.min_distance_m);
  }
  return d;
}

TEST(CellBus, FaultsOnTheCellStreamsAreCaughtAndTheDamperStillHolds) {
  RunResult cell = cell_faults_run(FaultStreams::cell, 0.02), all = cell_faults_run(FaultStreams::all, 0.001);
  for (RunResult* r : {&cell, &all}) {
    auto& injected = r->bus.injected;
    auto& detected = r->bus.detected;
    std::printf(
        "\n  on the cell's streams: %ld dropped, %ld corrupted, %ld delayed, %ld duplicated, %ld reordered; refused "
        "%ld wrong_crc, %ld repeated, "
        "%ld other; %ld setpoints taken; d_m %.4f m, outcome %s",
        injected["cell_drop"], injected["cell_corrupt"], injected["cell_delay"], injected["cell_duplicate"],
        injected["cell_reorder"], detected["controller_cell_wrong_crc"], detected["controller_cell_repeated"],
        detected["controller_cell_wrong_sequence"] + detected["controller_cell_refused_update"] +
            detected["controller_cell_stale_sync"],
        r->bus.setpoints_accepted, r->min_distance_m, to_string(r->outcome));
    for (const char* fault : {"cell_drop", "cell_corrupt", "cell_delay", "cell_duplicate", "cell_reorder"})
      CHECK(injected[fault] > 0);
    LONGS_EQUAL(injected["cell_corrupt"], detected["controller_cell_wrong_crc"]);
    LONGS_EQUAL(injected["cell_duplicate"], detected["controller_cell_repeated"]);
    LONGS_EQUAL(0, r->bus.unsafe_commands);
  }
  Scenario sc;
  cell_scenario("pa10_moving_point", sc);
  CHECK_TRUE(cell.outcome == Outcome::ok);
  LONGS_EQUAL(0, cell.bus.injected["drop"] - cell.bus.injected["cell_drop"]);  // the drives' streams untouched
  CHECK(cell.min_distance_m >= sc.damper.safe_m - cell.clearance_margin.margin_m);
  const double stop_s = all.bus.safe_stop_at_s >= 0 ? all.bus.safe_stop_at_s : all.final_time_s + 1;
  std::printf("\n  every stream faulted: %s (%s, left OPERATIONAL at %.3f s), min d_m while OPERATIONAL %.4f m",
              to_string(all.outcome), all.bus.fault_reason.c_str(), all.bus.safe_stop_at_s,
              min_distance_until_m(all, stop_s));
  CHECK(stop_s > 2.0);  // past the point's approach (it stops at 1 s, the arm passes it until about 2 s)
  CHECK(min_distance_until_m(all, stop_s) >= sc.damper.safe_m);
}

// The pose task from the planner's setpoints (q_d and omega_d in each knot) at 100 Hz over the bus: the
// Panda past a point holding its tool's orientation tracks within twice the 1 kHz direct run's MAV of e and
// of e_o, and keeps the same distance from the obstacle.
TEST(CellBus, PoseSetpointsAt100HzTrackWithinTwiceTheDirectRunsError) {
  Scenario sc;
  std::string error;
  CHECK_TRUE(extended_scenario("panda_pose_point", sc));
  sc.setpoint_rate_hz = 100;
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::loopback;
  const RunResult bus = run_simulation(sc, o);
  sc.setpoint_rate_hz = 0;
  o.bus = Bus::direct;
  const RunResult direct = run_simulation(sc, o);
  std::printf(
      "\n  Panda pose from 100 Hz setpoints: max MAV e %.4e m, e_o %.4e rad, d_m %.4f m; direct at 1 kHz %.4e m, %.4e "
      "rad, %.4f m; %ld setpoints",
      bus.mav_error_m.maxCoeff(), bus.mav_orientation_error_rad.maxCoeff(), bus.min_distance_m,
      direct.mav_error_m.maxCoeff(), direct.mav_orientation_error_rad.maxCoeff(), direct.min_distance_m,
      bus.bus.setpoints_accepted);
  CHECK_TRUE(bus.outcome == Outcome::ok);
  for (int i = 0; i < 3; ++i) {
    CHECK(bus.mav_error_m(i) <= 2 * direct.mav_error_m(i));
    CHECK(bus.mav_orientation_error_rad(i) <= 2 * direct.mav_orientation_error_rad(i) + 1e-9);
  }
  CHECK(bus.min_distance_m > sc.safety_distance_m);
  LONGS_EQUAL(1000, bus.bus.setpoints_accepted);
}

// A fixture the perception does not report ("perceived": false) beside the moving point: the controller
// avoids it from its configuration, it never goes stale, and the perception sends the moving point's
// updates only (both rates 100 Hz).
TEST(CellBus, AFixtureThePerceptionDoesNotReportNeverGoesStale) {
  Scenario sc;
  std::string error;
  const bool parsed =
      parse_scenario(R"({"extends": "point", "avoidance": "damper", "setpoint_rate_hz": 100, "obstacle_rate_hz": 100,
      "obstacles": [{"type": "point", "position_m": [0.0212132, -0.25, 1.2446093],
                     "motion": {"type": "waypoints", "points": [[0, 0.0212132, -0.25, 1.2446093], [1, 0.0212132, 0.05, 1.2446093]]}},
                    {"type": "point", "position_m": [-0.29, -0.06, 0.72], "perceived": false}]})",
                     "fixture", sc, error);
  STRCMP_EQUAL("", error.c_str());
  CHECK_TRUE(parsed);
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::loopback;
  o.avoidance = ntoa::AvoidanceMode::damper;
  const RunResult r = run_simulation(sc, o);
  std::printf("\n  moving point and a fixture: outcome %s, d_m %.4f m, %ld of %ld updates taken", to_string(r.outcome),
              r.min_distance_m, r.bus.obstacle_updates_accepted, r.bus.obstacle_updates_sent);
  CHECK_TRUE(r.outcome == Outcome::ok);
  LONGS_EQUAL(1001, r.bus.obstacle_updates_sent);  // one obstacle's, at 100 Hz over 10 s
  LONGS_EQUAL(r.bus.obstacle_updates_sent, r.bus.obstacle_updates_accepted);
  CHECK(r.min_distance_m >= sc.damper.safe_m - r.clearance_margin.margin_m);
}
