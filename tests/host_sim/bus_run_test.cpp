// SPDX-License-Identifier: Apache-2.0
// The scenario through the full CAN path (drive emulators -> frames -> firmware ControlLoop -> frames ->
// drives) on the loopback bus: without faults it equals the direct discrete run to 1e-9 m; with faults
// injected no unsafe command leaves the controller, every corruption and duplicate is detected, and a
// silenced drive stops the arm within the documented tolerance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/simulator.hpp"
#include "run_compare.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa::sim;
using ntoa::ScalarKind;

RunResult simulate_point(Bus bus, ScalarKind scalar, const FaultSpec& faults = {}, NoiseKind noise = NoiseKind::zero,
                         const std::string& scene = "point") {
  Scenario sc;
  CHECK_TRUE(builtin_scenario(scene, sc));
  RunOptions o = ntoa::test::discrete_options(bus, scalar, faults);
  o.noise = noise;
  return run_simulation(sc, o);
}

}  // namespace

TEST_GROUP(BusRun){};

TEST(BusRun, WithoutFaultsEqualsTheDirectRun) {
  for (const char* scene : {"point", "window"}) {
    for (ScalarKind scalar : {ScalarKind::double_, ScalarKind::fixed}) {
      const RunResult direct = simulate_point(Bus::direct, scalar, {}, NoiseKind::zero, scene);
      const RunResult bus = simulate_point(Bus::loopback, scalar, {}, NoiseKind::zero, scene);
      CHECK_FALSE(bus.failed);
      const double gap = ntoa::test::max_position_gap_m(direct, bus);
      std::printf("\n  %s %s: loopback vs direct, max |p_bus - p_direct| = %.2e m", scene, to_string(scalar), gap);
      CHECK(gap <= 1e-9);
      LONGS_EQUAL(0, bus.bus.unsafe_commands);
      LONGS_EQUAL(0, bus.bus.detected_total);
      CHECK(bus.bus.safe_stop_at_s < 0);
      STRCMP_EQUAL("operational", bus.bus.final_state.c_str());
    }
  }
}

TEST(BusRun, FloatControllerMatchesWithinItsOwnRounding) {
  // float carries 24 bits: rounding the wire position to float differs from rounding the plant's double
  // by up to one float ulp (2.4e-7 rad at 4 rad), so the two runs agree at the float level, not to 1e-9.
  const RunResult direct = simulate_point(Bus::direct, ScalarKind::float_);
  const RunResult bus = simulate_point(Bus::loopback, ScalarKind::float_);
  const double gap = ntoa::test::max_position_gap_m(direct, bus);
  std::printf("\n  point float: loopback vs direct, max gap = %.2e m", gap);
  CHECK_FALSE(bus.failed);
  CHECK(gap <= 1e-6);
}

TEST(BusRun, NoiseInjectedAtTheDrivesActsLikeTheDirectRunsNoise) {
  const RunResult direct = simulate_point(Bus::direct, ScalarKind::double_, {}, NoiseKind::time_varying);
  const RunResult bus = simulate_point(Bus::loopback, ScalarKind::double_, {}, NoiseKind::time_varying);
  const double gap = ntoa::test::max_position_gap_m(direct, bus);
  std::printf("\n  time-varying noise: loopback vs direct, max gap = %.2e m (MAV x %.3e vs %.3e)", gap,
              bus.mav_error_m(0), direct.mav_error_m(0));
  CHECK(gap <= 1e-6);
}

TEST(BusRun, FaultInjectedPointRunSendsNoUnsafeCommand) {
  FaultSpec f;
  f.drop = 0.002;
  f.corrupt = 0.002;
  f.delay = 0.002;
  f.duplicate = 0.002;
  f.reorder = 0.002;
  f.seed = 7;
  const RunResult r = simulate_point(Bus::loopback, ScalarKind::double_, f);
  std::printf("\n  faults injected %ld, detected %ld, commands %ld, unsafe %ld, left OPERATIONAL at %.3f s",
              r.bus.injected_total, r.bus.detected_total, r.bus.commands, r.bus.unsafe_commands, r.bus.safe_stop_at_s);
  CHECK(r.bus.injected_total > 100);
  LONGS_EQUAL(0, r.bus.unsafe_commands);
  CHECK_FALSE(r.failed);
  // Every corrupted frame fails a CRC somewhere (controller for states, drives for SYNC and commands: a
  // command or SYNC reaches seven drives); every duplicate is caught as a repetition.
  const long crc = 7 * r.bus.detected.at("controller_wrong_crc") + r.bus.detected.at("drives_wrong_crc");
  LONGS_EQUAL(7 * r.bus.injected.at("corrupt"), crc);
}

TEST(BusRun, CorruptionsAndDuplicatesAreAllDetectedAndBridged) {
  FaultSpec f;
  f.corrupt = 0.01;
  f.duplicate = 0.01;
  f.seed = 3;
  const RunResult r = simulate_point(Bus::loopback, ScalarKind::double_, f);
  LONGS_EQUAL(0, r.bus.unsafe_commands);
  // Per state frame: corrupt -> controller wrong_crc; duplicate -> controller repeated. Per SYNC or
  // command frame: seen by all seven drives.
  const long detected_corrupt = r.bus.detected.at("controller_wrong_crc") * 7 + r.bus.detected.at("drives_wrong_crc");
  const long detected_duplicate = r.bus.detected.at("controller_repeated") * 7 + r.bus.detected.at("drives_repeated");
  std::printf(
      "\n  corrupt %ld injected (%ld controller + %ld drive detections), duplicate %ld injected; stop at %.3f s",
      r.bus.injected.at("corrupt"), r.bus.detected.at("controller_wrong_crc"), r.bus.detected.at("drives_wrong_crc"),
      r.bus.injected.at("duplicate"), r.bus.safe_stop_at_s);
  CHECK(r.bus.injected.at("corrupt") > 50);
  LONGS_EQUAL(7 * r.bus.injected.at("corrupt"), detected_corrupt);
  LONGS_EQUAL(7 * r.bus.injected.at("duplicate"), detected_duplicate);
}

TEST(BusRun, SilencedDriveStopsTheArmWithinTheTolerance) {
  FaultSpec f;
  f.silences = {{4, 3.0}};
  const RunResult r = simulate_point(Bus::loopback, ScalarKind::double_, f);
  LONGS_EQUAL(0, r.bus.unsafe_commands);
  STRCMP_EQUAL("safe_stop", r.bus.final_state.c_str());
  STRCMP_EQUAL("joint_stale", r.bus.fault_reason.c_str());
  // One missed cycle is bridged, the second latches SAFE_STOP: 1 ms after the silence at 1 kHz.
  DOUBLES_EQUAL(3.001, r.bus.safe_stop_at_s, 1e-9);
  CHECK_FALSE(r.failed);  // a deliberate stop, not a divergence
  // The arm is at rest after the stop: the last two samples are the same pose.
  const auto& last = r.samples.back().theta_rad;
  const auto& before = r.samples[r.samples.size() - 2].theta_rad;
  DOUBLES_EQUAL(0.0, (last - before).norm(), 1e-15);
}

TEST(BusRun, BridgedJointsArePredictedFromTheLastCommand) {
  // Dropped frames are bridged with theta + h qd_last: over 71 drops the run stays within 2.8e-7 m of the
  // fault-free one; holding the stale value instead gives 3.8e-6 m (the one-period delay of each miss).
  FaultSpec f;
  f.drop = 0.001;
  f.seed = 5;
  const RunResult clean = simulate_point(Bus::loopback, ScalarKind::double_);
  const RunResult dropped = simulate_point(Bus::loopback, ScalarKind::double_, f);
  CHECK(dropped.bus.injected.at("drop") > 20);
  double gap = 0;
  for (std::size_t i = 0; i < dropped.samples.size(); ++i) {
    if (dropped.bus.safe_stop_at_s >= 0 && dropped.samples[i].t_s >= dropped.bus.safe_stop_at_s) break;
    gap = std::max(gap, (clean.samples[i].position_m - dropped.samples[i].position_m).norm());
  }
  std::printf("\n  %ld drops bridged: max gap to the fault-free run %.2e m", dropped.bus.injected.at("drop"), gap);
  CHECK(gap <= 1e-6);
}

// The judge reads every slot of the arm's command: an over-limit velocity for joint 8 of an 8-joint arm is
// unsafe, and a judge sized for 7 joints would not see it.
TEST(BusRun, TheJudgeReadsEverySlotOfTheArmsCommand) {
  ntoa::protocol::JointCommandWireOf<8> w{};
  w.velocity_q28[7] = 2 << ntoa::protocol::kCommandFractionBits;  // 2 rad/s, over the 1 rad/s limit
  w.controller_state = static_cast<std::uint8_t>(ntoa::app::LoopState::operational);
  std::uint8_t payload[ntoa::protocol::joint_command_bytes(8)];
  ntoa::protocol::encode_joint_command<8>(w, payload);
  const ntoa::hal::CanFrame command =
      ntoa::hal::make_frame(ntoa::protocol::kJointCommandId, payload, sizeof payload, true);
  const int controller = 0;  // the controller's port on the bus
  int delay = 0;
  FaultInjector eight({}, controller, Eigen::VectorXd::Ones(8), 1);
  eight.on_send(controller, command, delay);
  LONGS_EQUAL(1, eight.commands_seen());
  LONGS_EQUAL(1, eight.unsafe_commands());
  FaultInjector seven({}, controller, Eigen::VectorXd::Ones(7), 1);
  seven.on_send(controller, command, delay);
  LONGS_EQUAL(0, seven.unsafe_commands());
  CHECK_THROWS(std::invalid_argument, FaultInjector({}, controller, Eigen::VectorXd::Ones(10), 1));
}
