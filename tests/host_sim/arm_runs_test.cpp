// SPDX-License-Identifier: Apache-2.0
// Simulator runs of the arms beyond the paper's PA10 (scenario "robot" and "task"), judged by KDL (arm_runs.hpp):
// the joint trajectory a run records is put through kdl_parser's chain of the robot's URDF (tests/support/urdf,
// typed from the maker's joint origins), and the tool it gives must follow the circle and, for a pose task,
// keep its initial orientation (or turn to the path's), with the escape acting in the null space that remains.
// The arms typed as robot blocks: robot_block_runs_test.cpp.
#include "arm_runs.hpp"

using namespace ntoa::test;

TEST_GROUP(ArmRuns){};

TEST(ArmRuns, PandaPoseTaskFollowsTheCircleAndHoldsItsOrientationInKdlsChain) {
  // An obstacle beside the forearm's path: the escape acts (NTOA keeps 0.05 m where MVN does not), in the
  // one-dimensional null space the pose task leaves, so the tool neither leaves the circle nor turns.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_point", sc));
  RunOptions o;
  const RunResult ntoa = run_simulation(sc, o);
  CHECK_TRUE(ntoa.outcome == Outcome::ok);
  STRCMP_EQUAL("pose", ntoa.task.c_str());
  LONGS_EQUAL(7, ntoa.joints);
  const KdlTrack k = track_in_kdl(ntoa, "panda", "base_link", "flange");
  std::printf("\n  Panda pose task, NTOA: d_m %.4f m, tool off the circle %.1e m, turned %.1e rad (KDL)",
              ntoa.min_distance_m, k.position_m, k.orientation_rad);
  CHECK(ntoa.min_distance_m > sc.safety_distance_m);
  CHECK(k.position_m < 1e-9);
  CHECK(k.orientation_rad < 1e-9);
  CHECK(ntoa.mav_orientation_error_rad.maxCoeff() < 1e-9);
  // The start the JSON reports is KDL's tool position at theta(0).
  CHECK((ntoa.start_position_m - k.start_m).norm() < 1e-12);

  o.scheme = ntoa::SchemeKind::mvn;
  const RunResult mvn = run_simulation(sc, o);
  CHECK(mvn.min_distance_m < sc.safety_distance_m);
}

TEST(ArmRuns, PoseTaskInEveryScalarAtOneKilohertz) {
  const Scenario sc = arm_scene(R"({"robot": "panda", "task": "pose", "path": {"radius_m": 0.1}, "kp": 20, "ki": 20})");
  RunOptions o;
  o.mode = Mode::discrete;
  for (ntoa::ScalarKind scalar : {ntoa::ScalarKind::double_, ntoa::ScalarKind::float_, ntoa::ScalarKind::fixed}) {
    o.scalar = scalar;
    const RunResult r = run_simulation(sc, o);
    const KdlTrack k = track_in_kdl(r, "panda", "base_link", "flange");
    std::printf("\n  Panda pose task, 1 kHz, %s: tool off the circle %.1e m, turned %.1e rad (KDL)",
                ntoa::to_string(scalar), k.position_m, k.orientation_rad);
    CHECK_TRUE(r.outcome == Outcome::ok);
    CHECK(k.position_m < 2e-5);
    CHECK(k.orientation_rad < 2e-5);
  }
}

TEST(ArmRuns, Ur5eWithSixJointsFollowsTheCircleInKdlsChain) {
  Scenario sc;
  CHECK_TRUE(extended_scenario("ur5e_position_elbow", sc));
  const RunResult r = run_simulation(sc, RunOptions{});
  CHECK_TRUE(r.outcome == Outcome::ok);
  LONGS_EQUAL(6, r.joints);
  LONGS_EQUAL(6, static_cast<long>(r.samples.front().theta_rad.size()));
  LONGS_EQUAL(12, static_cast<long>(r.samples.front().link_ends_m.size()));
  const KdlTrack k = track_in_kdl(r, "ur5e", "base_link_inertia", "wrist_3_tip");
  std::printf("\n  UR5e position task, NTOA: d_m %.4f m, tool off the circle %.1e m (KDL)", r.min_distance_m,
              k.position_m);
  CHECK(r.min_distance_m > sc.safety_distance_m);
  CHECK(k.position_m < 1e-9);
}

TEST(ArmRuns, PandaPoseTaskPassesTheWindowAtOneKilohertz) {
  // The window the forearm passes: MVN comes within 0.05 m, NTOA (with a stronger escape than the paper's)
  // keeps it, and the tool keeps its orientation.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_window", sc));
  RunOptions o;
  o.mode = Mode::discrete;
  const RunResult ntoa = run_simulation(sc, o);
  const KdlTrack k = track_in_kdl(ntoa, "panda", "base_link", "flange");
  std::printf("\n  Panda pose task through the window, NTOA 1 kHz: d_m %.4f m, turned %.1e rad (KDL)",
              ntoa.min_distance_m, k.orientation_rad);
  CHECK_TRUE(ntoa.outcome == Outcome::ok);
  CHECK(ntoa.min_distance_m > sc.safety_distance_m);
  CHECK(k.orientation_rad < 2e-5);
  o.scheme = ntoa::SchemeKind::mvn;
  CHECK_TRUE(run_simulation(sc, o).outcome == Outcome::safety_violation);
}

TEST(ArmRuns, BusRunsAndNullSpaceRefusalsNameTheirField) {
  RunOptions o;
  o.mode = Mode::discrete;
  o.bus = Bus::socketcan;
  o.can_interface = "ntoa-none0";  // no such interface: the run gets as far as opening it (the vcan suite runs it)
  const RunResult ur = run_simulation(arm_scene(R"({"robot": "ur5e"})"), o);
  CHECK_FALSE(ur.input_rejected());
  CHECK_FALSE(ur.bus.open_error.empty());
  o.bus = Bus::loopback;
  o.faults.silences = {{7, 1.0}};
  const RunResult silence = run_simulation(arm_scene(R"({"robot": "ur5e"})"), o);
  CHECK_TRUE(silence.input_rejected());
  STRCMP_EQUAL("--silence: joint 7, but the arm has 6 joints", silence.reason.c_str());
  o.faults.silences.clear();
  // A 6-joint arm with a pose task has no null space: refused, on the bus and direct, with kappa from the
  // command line too.
  const Scenario ur5e_pose = arm_scene(R"({"robot": "ur5e", "task": "pose", "path": {"radius_m": 0.1}})");
  const RunResult on_bus = run_simulation(ur5e_pose, o);
  CHECK_TRUE(on_bus.input_rejected());
  CHECK(on_bus.reason.rfind("task: a pose task on the ur5e (6 joints) leaves no null space", 0) == 0);
  o.bus = Bus::socketcan;
  const RunResult on_socket = run_simulation(ur5e_pose, o);  // refused before the interface is opened
  CHECK_TRUE(on_socket.input_rejected());
  CHECK(on_socket.bus.open_error.empty());
  CHECK(on_socket.reason.rfind("task: a pose task on the ur5e (6 joints) leaves no null space", 0) == 0);
  o = RunOptions{};
  o.kappa = 1.0;
  const RunResult none = run_simulation(ur5e_pose, o);
  CHECK_TRUE(none.input_rejected());
  CHECK(none.reason.rfind("task: a pose task on the ur5e (6 joints) leaves no null space", 0) == 0);
  // Without the escape (MVN) the same scene runs, and tracks position and orientation.
  o.scheme = ntoa::SchemeKind::mvn;
  const RunResult mvn = run_simulation(ur5e_pose, o);
  CHECK_TRUE(mvn.outcome == Outcome::ok);
  CHECK(mvn.mav_orientation_error_rad.maxCoeff() < 1e-9);
}

TEST(ArmRuns, PoseTaskGainsArePoleMatchedOnEveryRowAndItsOrientationJudged) {
  // kP = kI = 2500 at 1 kHz: beyond h kP = 1 the discrete loop pole-matches the gains, on the orientation
  // rows as on the position rows; a pose run whose orientation error passes the limit is diverged.
  Scenario sc;
  CHECK_TRUE(extended_scenario("panda_pose_point", sc));
  RunOptions o;
  o.mode = Mode::discrete;
  o.kp = o.ki = 2500;
  const RunResult r = run_simulation(sc, o);
  std::printf("\n  Panda pose task, kP = kI = 2500 at 1 kHz: MAV e %.1e m, MAV e_o %.1e rad", r.mav_error_m.maxCoeff(),
              r.mav_orientation_error_rad.maxCoeff());
  CHECK_TRUE(r.gains_mapped);
  CHECK_TRUE(r.outcome == Outcome::ok);
  CHECK(r.mav_orientation_error_rad.maxCoeff() < 1e-5);
  sc.divergence_limit_rad = 1e-9;
  const RunResult tight = run_simulation(sc, o);
  CHECK_TRUE(tight.outcome == Outcome::diverged);
  CHECK(tight.reason.rfind("orientation error diverged", 0) == 0);
}

TEST(ArmRuns, PoseTaskTurnsTheToolToTheOrientationThePathGives) {
  // The path's orientation, 0.05 rad about a tilted axis from the ready pose's (within the 0.1 rad
  // divergence limit): the tool turns to it and holds it, in KDL's chain, while following the circle.
  const KDL::Chain chain =
      ntoa::test::urdf_chain(std::string(NTOA_SOURCE_DIR) + "/tests/support/urdf/panda.urdf", "base_link", "flange");
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray ready(7);
  const double q0[7] = {0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483};
  for (unsigned i = 0; i < 7; ++i) ready(i) = q0[i];
  KDL::Frame start;
  CHECK(fk.JntToCart(ready, start) >= 0);
  const KDL::Rotation desired = start.M * KDL::Rotation::Rot(KDL::Vector(1, 1, 0), 0.05);
  double roll = 0, pitch = 0, yaw = 0;
  desired.GetRPY(roll, pitch, yaw);
  char path[256];
  std::snprintf(path, sizeof path, R"("path": {"radius_m": 0.1, "orientation_rpy_rad": [%.17g, %.17g, %.17g]})", roll,
                pitch, yaw);
  const RunResult r =
      run_simulation(arm_scene(std::string(R"({"robot": "panda", "task": "pose", )") + path + "}"), RunOptions{});
  CHECK_TRUE(r.outcome == Outcome::ok);
  const auto angle_to_desired = [&](const Sample& s) {
    KDL::JntArray q(7);
    for (unsigned i = 0; i < 7; ++i) q(i) = s.theta_rad(static_cast<Eigen::Index>(i));
    KDL::Frame f;
    CHECK(fk.JntToCart(q, f) >= 0);
    KDL::Vector axis;
    return (desired.Inverse() * f.M).GetRotAngle(axis, 1e-15);
  };
  const double first = angle_to_desired(r.samples.front()), last = angle_to_desired(r.samples.back());
  std::printf("\n  Panda pose task to the path's orientation: %.3f rad at t = 0, %.1e rad at the end (KDL)", first,
              last);
  DOUBLES_EQUAL(0.05, first, 1e-12);
  // kP = kI = 10: e'' + kP e' + kI e = 0 has its slower root at -1.13 /s, so after the path's 10 s the error
  // is below 0.05 e^(-10) rad (held at the start orientation it would stay at 0.05 rad).
  CHECK(last < 0.05 * std::exp(-10.0));
  // Not a pose task: refused by name.
  Scenario sc;
  std::string error;
  CHECK_FALSE(parse_scenario(std::string("{") + path + "}", "position", sc, error));
  CHECK(error.find("path.orientation_rpy_rad: applies to the pose task") != std::string::npos);
}

namespace {

RunResult discrete_run(const Scenario& sc, Bus bus, ntoa::ScalarKind scalar, double rate_hz,
                       const FaultSpec& faults = {}) {
  RunOptions o = ntoa::test::discrete_options(bus, scalar, faults);
  o.rate_hz = rate_hz;
  return run_simulation(sc, o);
}

}  // namespace

// The drives, the fault injector's judge and the control loop for the arm's own joint count: without faults
// a loopback run is the direct run of the same scalar; a silenced last drive stops the arm safely.
TEST(ArmRuns, SixSevenAndEightJointArmsRunOverTheLoopbackBusAsTheyRunDirect) {
  const EightJointArm eight;
  const struct {
    const char* name;
    Scenario sc;
    double rate_hz;
  } arms[] = {
      {"ur5e (6 joints)", arm_scene(R"({"robot": "ur5e", "path": {"radius_m": 0.1}})"), 1000.0},
      {"panda block (7 joints, 6 links)",
       arm_scene(
           std::string("{") + kPandaBlock + ", " + kPandaReady +
           R"(, "path": {"radius_m": 0.1}, "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}]})"),
       1000.0},
      {"8-joint block",
       arm_scene("{" + eight.json() + R"(, "theta0_rad": [0, 0.4, 0, -1.0, 0, 0.8, 0, 0], "path": {"radius_m": 0.1}})"),
       850.0},  // 8 joints do not fit 60 % of the bus at 1 kHz
  };
  for (const auto& arm : arms) {
    for (const ntoa::ScalarKind scalar : {ntoa::ScalarKind::double_, ntoa::ScalarKind::fixed}) {
      const RunResult direct = discrete_run(arm.sc, Bus::direct, scalar, arm.rate_hz);
      const RunResult bus = discrete_run(arm.sc, Bus::loopback, scalar, arm.rate_hz);
      CHECK_TRUE(direct.outcome == Outcome::ok);
      CHECK_TRUE(bus.outcome == Outcome::ok);
      // On the wire a command has 2^-28 rad/s steps (a Q31.32 controller's own are 2^-32): the PI feedback holds
      // the rounding of each of J joints to about 2^-28 / kP rad, within a reach of 1 m. Positions go out
      // with 2^-32 rad steps, which a double controller sees.
      const double bound =
          scalar == ntoa::ScalarKind::fixed ? arm.sc.joints() * std::ldexp(1.0, -28) / arm.sc.kp * 1.0 : 1e-9;
      const double gap = ntoa::test::max_position_gap_m(direct, bus);
      std::printf("\n  %s %s over the loopback bus: %ld commands, max |p_bus - p_direct| = %.2e m (bound %.1e m)",
                  arm.name, ntoa::to_string(scalar), bus.bus.commands, gap, bound);
      CHECK(gap <= bound);
      CHECK(bus.bus.commands >= bus.steps);
      LONGS_EQUAL(0, bus.bus.unsafe_commands);
      LONGS_EQUAL(0, bus.bus.detected_total);
      STRCMP_EQUAL("operational", bus.bus.final_state.c_str());
    }
    // The last joint's drive falls silent: the controller leaves OPERATIONAL, nothing unsafe goes out.
    FaultSpec silence;
    silence.silences = {{arm.sc.joints(), 1.0}};
    const RunResult stopped = discrete_run(arm.sc, Bus::loopback, ntoa::ScalarKind::double_, arm.rate_hz, silence);
    std::printf("\n  %s, drive %d silent from 1 s: left OPERATIONAL at %.3f s, %ld unsafe", arm.name, arm.sc.joints(),
                stopped.bus.safe_stop_at_s, stopped.bus.unsafe_commands);
    // The loop bridges max_missed_cycles (1) missing samples, then leaves OPERATIONAL: within two periods.
    CHECK(stopped.bus.safe_stop_at_s >= 1.0 && stopped.bus.safe_stop_at_s <= 1.0 + 2.0 / arm.rate_hz + 1e-9);
    LONGS_EQUAL(0, stopped.bus.unsafe_commands);
  }
  // At 1 kHz the 8-joint arm's table needs 69 % of the bus: the run is refused naming --rate (the loop
  // itself would refuse the period naming timing.period_us: unit.LoopConfiguration), and 869 Hz (a period of
  // 1151 us once rounded) is the fastest it takes.
  const RunResult fast = discrete_run(arms[2].sc, Bus::loopback, ntoa::ScalarKind::double_, 1000.0);
  CHECK_TRUE(fast.input_rejected());
  STRCMP_EQUAL(
      "--rate: 1000 Hz is faster than the 8-joint arm's message table allows within 60 % of the bus (a period of at "
      "least 1151 us: at most 869 Hz)",
      fast.reason.c_str());
  CHECK_TRUE(discrete_run(arms[2].sc, Bus::socketcan, ntoa::ScalarKind::double_, 870.0).input_rejected());  // 1149 us
  CHECK_FALSE(arms[2].sc.bus_rate_refusal(869.0, "--rate").has_value());                                    // 1151 us
}

// The pose task on the bus: the loop tracks the whole TaskReference (r_d, r_d_dot and q_d), and without
// faults a loopback run moves the arm as the direct run of the same scalar does: the two tool frames, put
// through KDL's chain of the maker's joint origins (or of the block's DH table), coincide in position and
// orientation; over the bus the Panda's tool, in KDL, stays on the circle with its orientation held.
TEST(ArmRuns, PoseTaskRunsOverTheLoopbackBusAsItRunsDirect) {
  Scenario panda;
  CHECK_TRUE(extended_scenario("panda_pose_point", panda));
  const EightJointArm eight;
  const struct {
    const char* name;
    Scenario sc;
    ntoa::SchemeKind scheme;
    double rate_hz;
    KDL::Chain chain;
  } arms[] = {
      {"panda pose past a point (7 joints, NTOA)", panda, ntoa::SchemeKind::ntoa, 1000.0,
       maker_chain("panda", "base_link", "flange")},
      {"ur5e pose (6 joints, NTOA with kappa 0: no null space)",
       arm_scene(R"({"robot": "ur5e", "task": "pose", "kappa": 0, "path": {"radius_m": 0.1}})"), ntoa::SchemeKind::ntoa,
       1000.0, maker_chain("ur5e", "base_link_inertia", "wrist_3_tip")},
      {"8-joint block pose (NTOA)",
       arm_scene("{" + eight.json() +
                 R"(, "task": "pose", "theta0_rad": [0, 0.4, 0, -1.0, 0, 0.8, 0, 0], "path": {"radius_m": 0.1}})"),
       ntoa::SchemeKind::ntoa, 850.0, eight.chain()},
  };
  for (const auto& arm : arms) {
    for (const ntoa::ScalarKind scalar : {ntoa::ScalarKind::double_, ntoa::ScalarKind::fixed}) {
      RunOptions o = ntoa::test::discrete_options(Bus::direct, scalar);
      o.rate_hz = arm.rate_hz;
      o.scheme = arm.scheme;
      const RunResult direct = run_simulation(arm.sc, o);
      o.bus = Bus::loopback;
      const RunResult bus = run_simulation(arm.sc, o);
      CHECK_TRUE(direct.outcome == Outcome::ok);
      CHECK_TRUE(bus.outcome == Outcome::ok);
      STRCMP_EQUAL("pose", bus.task.c_str());
      // The wire's 2^-28 rad/s command steps, as for the position task; on the rotational rows each joint's
      // step turns the tool by at most the step (unit joint axes), within the same bound.
      const double bound =
          scalar == ntoa::ScalarKind::fixed ? arm.sc.joints() * std::ldexp(1.0, -28) / arm.sc.kp : 1e-9;
      const KdlGap g = gap_in_chain(direct, bus, arm.chain);
      std::printf(
          "\n  %s %s over the loopback bus: tool frames of bus and direct run %.2e m, %.2e rad apart (bound %.1e), "
          "MAV e_o %.1e rad, d_m %.4f m",
          arm.name, ntoa::to_string(scalar), g.position_m, g.orientation_rad, bound,
          bus.mav_orientation_error_rad.maxCoeff(), bus.min_distance_m);
      CHECK(g.position_m <= bound);
      CHECK(g.orientation_rad <= bound);
      // The truth observer's orientation error is the direct run's (in double the controller's own e_o is true).
      if (scalar == ntoa::ScalarKind::double_) {
        CHECK((bus.mav_orientation_error_rad - direct.mav_orientation_error_rad).cwiseAbs().maxCoeff() <= bound);
      }
      LONGS_EQUAL(0, bus.bus.unsafe_commands);
      LONGS_EQUAL(0, bus.bus.detected_total);
      STRCMP_EQUAL("operational", bus.bus.final_state.c_str());
    }
  }
  // With the noise of eq. (7): the direct run adds delta to the position rows of v_task, the bus run adds
  // J^+ [delta; 0] at the drives; the same motion while no joint velocity saturates.
  RunOptions noisy = ntoa::test::discrete_options(Bus::direct, ntoa::ScalarKind::double_);
  noisy.noise = NoiseKind::time_varying;
  const RunResult noisy_direct = run_simulation(panda, noisy);
  noisy.bus = Bus::loopback;
  const RunResult noisy_bus = run_simulation(panda, noisy);
  const KdlGap noisy_gap = gap_in_chain(noisy_direct, noisy_bus, arms[0].chain);
  std::printf("\n  panda pose with time-varying noise: bus and direct tool frames %.2e m, %.2e rad apart, MAV e %.2e m",
              noisy_gap.position_m, noisy_gap.orientation_rad, noisy_bus.mav_error_m.maxCoeff());
  CHECK_TRUE(noisy_bus.outcome == Outcome::ok);
  LONGS_EQUAL(0, noisy_bus.saturated_steps);
  CHECK(noisy_bus.mav_error_m.maxCoeff() > 1e-4);  // the noise acts
  CHECK(noisy_gap.position_m <= 1e-9);
  CHECK(noisy_gap.orientation_rad <= 1e-9);
  const RunResult bus = run_simulation(panda, ntoa::test::discrete_options(Bus::loopback, ntoa::ScalarKind::double_));
  const KdlTrack k = track_in_kdl(bus, "panda", "base_link", "flange");
  std::printf("\n  panda pose over the loopback bus, in KDL: tool off the circle %.1e m, turned %.1e rad", k.position_m,
              k.orientation_rad);
  CHECK(k.position_m < 2e-5);
  CHECK(k.orientation_rad < 2e-5);
  CHECK(bus.min_distance_m > panda.safety_distance_m);
}
