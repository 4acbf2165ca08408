// SPDX-License-Identifier: Apache-2.0
// The control-loop application on the loopback bus: no command before every drive is fresh, OPERATIONAL
// commands finite and within limits, a silenced joint trips SAFE_STOP after the tolerated misses with zero
// commands from then on, corrupt frames are counted and never used, overruns trip SAFE_STOP, reset recovers.
#include "dbc_file.hpp"
#include "recording_port.hpp"
#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/cell/arm.hpp"
#include "ntoa/cell/arm_instances.hpp"
#include "fake_clock.hpp"
#include "joint_state_ids.hpp"

#include <CppUTest/TestHarness.h>

namespace {

template <int TaskDim>
using LoopOf = ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1, TaskDim>;
using Loop = LoopOf<ntoa::kPositionTask>;
using ntoa::app::LoopState;
namespace proto = ntoa::protocol;

// The loop of a position (or pose) task on a bus with the PA10's drives played by hand.
template <int TaskDim = ntoa::kPositionTask>
struct RigOf {
  ntoa::hal::LoopbackBus<2, 64> bus;
  ntoa::test::FakeClock clock{10};                         // each reading advances 10 us: compute time 10 us per cycle
  ntoa::test::RecordingPort controller_port{bus.port(0)};  // what the loop tries to send, before the bus judges it
  ntoa::hal::CanPort& drives = bus.port(1);
  LoopOf<TaskDim> loop{controller_port, clock};
  std::array<proto::E2eProtector, 7> protectors = ntoa::test::joint_state_protectors<7>();
  ntoa::Vector<double, 7> theta;
  ntoa::Vector3<double> target;
  typename LoopOf<TaskDim>::Reference reference{};  // a pose task's cycles track this (with target as its position)
  std::vector<ntoa::hal::CanFrame> seen;            // every frame the controller sent in the last step

  const ntoa::hal::CanFrame* find(std::uint32_t id) const {
    for (const auto& f : seen)
      if (f.id == id) return &f;
    return nullptr;
  }

  explicit RigOf(const ntoa::app::LoopConfig& config = {}) {
    theta << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(ntoa::pa10_model<double>(), theta, pose);
    target = pose.end_effector_m() + ntoa::Vector3<double>(0.001, 0, 0);
    ntoa::ObstacleSet<double, 1> obstacles;
    CHECK_TRUE(loop.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                              obstacles, config) == ntoa::ConfigStatus::ok);
  }

  void send_state(int joint, bool corrupt = false, int age = 0) {
    std::uint8_t p[proto::kJointStateBytes];
    proto::encode_joint_state({std::llround(std::ldexp(theta(joint - 1), proto::kPositionFractionBits)), 0}, p);
    // The drive's counter is the SYNC cycle it answers (the loop's cycle count while a cycle runs).
    protectors[static_cast<std::size_t>(joint - 1)].protect(
        p, sizeof p, static_cast<std::uint8_t>((loop.cycles() - static_cast<std::uint64_t>(age)) & 0x0Fu));
    if (corrupt) p[3] ^= 0x04;
    drives.send(ntoa::hal::make_frame(static_cast<std::uint32_t>(0x180 + joint), p, sizeof p, true));
  }

  // One cycle: the drives answer (all but `silent`), the controller runs; returns the decoded command.
  proto::JointCommandWire step(int silent = 0) {
    loop.begin_cycle();
    for (int j = 1; j <= 7; ++j) {
      if (j != silent) send_state(j);
    }
    if constexpr (TaskDim == ntoa::kPoseTask) {
      reference.position_m = target;
      loop.finish_cycle(reference, 1e-3);
    } else {
      loop.finish_cycle(target, ntoa::Vector3<double>::Zero(), 1e-3);
    }
    proto::JointCommandWire cmd{};
    ntoa::hal::CanFrame f;
    seen.clear();
    while (drives.receive(f) == ntoa::hal::CanStatus::ok) {
      seen.push_back(f);
      if (f.id == proto::kJointCommandId) {
        std::uint8_t p[proto::kJointCommandBytes];
        for (std::size_t i = 0; i < sizeof p; ++i) p[i] = f.data[i];
        cmd = proto::decode_joint_command(p);
      }
    }
    return cmd;
  }
};

using Rig = RigOf<>;

bool all_zero(const proto::JointCommandWire& c) {
  for (int j = 0; j < 7; ++j)
    if (c.velocity_q28[j] != 0) return false;
  return true;
}

}  // namespace

TEST_GROUP(ControlLoop){};

TEST(ControlLoop, NoCommandBeforeEveryDriveIsFresh) {
  Rig r;
  CHECK_TRUE(r.loop.state() == LoopState::waiting_for_drives);
  CHECK_TRUE(all_zero(r.step(4)));  // joint 4 missing
  CHECK_TRUE(r.loop.state() == LoopState::waiting_for_drives);
  const auto c = r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  CHECK_FALSE(all_zero(c));
  const auto limit = ntoa::pa10_model<double>().joint_velocity_max_radps;
  for (int j = 0; j < 7; ++j)
    CHECK(std::abs(std::ldexp(c.velocity_q28[j], -proto::kCommandFractionBits)) <= limit(j) + 1e-8);
}

// Every frame the controller sends (SYNC, command, controller state, heartbeat, EMCY on a safe stop) has a
// legal CAN length and the length docs/ntoa.dbc gives its id.
TEST(ControlLoop, EveryFrameItSendsHasTheDbcLength) {
  const auto dbc = ntoa::test::project_dbc();
  Rig r;
  for (int k = 0; k < 40; ++k) r.step(k >= 30 ? 3 : 0);  // joint 3 silent from cycle 30: SAFE_STOP and its EMCY
  long commands = 0;
  bool emergency = false;
  for (const auto& f : r.controller_port.sent) {
    const std::string problem = ntoa::test::frame_length_problem(dbc, f);
    if (!problem.empty()) FAIL(problem.c_str());
    emergency = emergency || f.id == proto::kEmergencyBase + proto::kControllerNode;
    commands += f.id == proto::kJointCommandId ? 1 : 0;
  }
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  CHECK_TRUE(emergency);
  LONGS_EQUAL(40, commands);  // one command per cycle, each of the DBC's 32 bytes
}

TEST(ControlLoop, SilencedJointTripsSafeStopAfterTheToleratedMiss) {
  Rig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  r.step(3);  // one miss is bridged
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  CHECK_TRUE(all_zero(r.step(3)));  // the second in a row is not
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::joint_stale);
  for (int k = 0; k < 5; ++k) CHECK_TRUE(all_zero(r.step()));  // latched: the drive's return changes nothing
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  r.loop.reset();
  CHECK_TRUE(r.loop.state() == LoopState::waiting_for_drives);
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
}

TEST(ControlLoop, CorruptFramesAreCountedAndNeverUsed) {
  Rig r;
  r.step();
  r.send_state(2, true);  // a corrupted extra frame
  r.step();
  LONGS_EQUAL(1, r.loop.rejected(ntoa::app::Reject::wrong_crc));
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  // Only corrupted frames from joint 5 for two cycles: stale, SAFE_STOP.
  for (int k = 0; k < 2; ++k) {
    r.send_state(5, true);
    r.step(5);
  }
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  LONGS_EQUAL(3, r.loop.rejected(ntoa::app::Reject::wrong_crc));
}

TEST(ControlLoop, RepeatedOverrunsTripSafeStop) {
  Rig r;
  r.step();
  r.clock.set_step_us(1000);  // every cycle now takes 1 ms against a 0.5 ms budget
  r.step();
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  r.step();  // the third overrun in a row: its command is already out, SAFE_STOP latches at the cycle's end
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::overrun);
  LONGS_EQUAL(3, r.loop.overruns());
  CHECK_TRUE(all_zero(r.step()));
}

TEST(ControlLoop, PublishesNmtHeartbeatControllerStateAndEmergency) {
  Rig r;
  r.step(1);  // waiting: NMT "start all", heartbeat (pre-operational), controller state
  const ntoa::hal::CanFrame* nmt = r.find(proto::kNmtId);
  CHECK_TRUE(nmt != nullptr);
  LONGS_EQUAL(static_cast<int>(proto::NmtCommand::start), nmt->data[0]);
  LONGS_EQUAL(0, nmt->data[1]);
  const ntoa::hal::CanFrame* hb = r.find(proto::kHeartbeatBase + proto::kControllerNode);
  CHECK_TRUE(hb != nullptr);
  LONGS_EQUAL(static_cast<int>(proto::NmtState::pre_operational), hb->data[0]);
  CHECK_TRUE(r.find(proto::kControllerStateId) != nullptr);
  CHECK_TRUE(r.find(proto::kEmergencyBase + proto::kControllerNode) == nullptr);
  r.step();  // OPERATIONAL: the state change is published at once, with an intact E2E header
  const ntoa::hal::CanFrame* cs = r.find(proto::kControllerStateId);
  CHECK_TRUE(cs != nullptr);
  proto::E2eChecker check(proto::kControllerStateId, 2);
  std::uint8_t p[proto::kControllerStateBytes];
  for (std::size_t i = 0; i < sizeof p; ++i) p[i] = cs->data[i];
  CHECK_TRUE(check.check(p, sizeof p) == proto::E2eStatus::ok);
  LONGS_EQUAL(static_cast<int>(LoopState::operational), proto::decode_controller_state(p).state);
  r.step(6);
  r.step(6);  // SAFE_STOP: one EMCY naming the joint, then no more
  const ntoa::hal::CanFrame* emcy = r.find(proto::kEmergencyBase + proto::kControllerNode);
  CHECK_TRUE(emcy != nullptr);
  LONGS_EQUAL(proto::kEmcyHeartbeat, emcy->data[0] | (emcy->data[1] << 8));
  LONGS_EQUAL(static_cast<int>(ntoa::app::FaultReason::joint_stale), emcy->data[3]);
  LONGS_EQUAL(6, emcy->data[4]);
  r.step();
  CHECK_TRUE(r.find(proto::kEmergencyBase + proto::kControllerNode) == nullptr);
}

TEST(ControlLoop, TimingKeepsLatenessAndComputeHistograms) {
  Rig r;
  r.clock.set_step_us(10);  // every clock reading advances 10 us: compute time 10 us per cycle
  for (int k = 0; k < 20; ++k) {
    r.clock.set_us(static_cast<std::uint64_t>(k) * 1000 + (k == 12 ? 300 : 0));  // cycle 12 starts 300 us late
    r.step();
  }
  const auto& timing = r.loop.timing();
  LONGS_EQUAL(1, timing.late_cycles());
  LONGS_EQUAL(300, timing.lateness().worst_us());
  LONGS_EQUAL(1, timing.lateness().bin(300 / timing.lateness().bin_width_us()));
  LONGS_EQUAL(20, timing.compute().bin(0));  // 10 us, well inside the first bin of the 500 us budget
  LONGS_EQUAL(10, timing.compute().worst_us());
  LONGS_EQUAL(0, timing.overruns());
}

TEST(ControlLoop, KicksTheWatchdogEveryCycleAndLogsTransitions) {
  struct CountingWatchdog final : ntoa::hal::Watchdog {
    void kick() override { ++kicks; }
    int kicks = 0;
  } watchdog;
  struct Lines final : ntoa::hal::LogSink {
    void write_line(const char* line) override { lines.emplace_back(line); }
    std::vector<std::string> lines;
  } log;
  Rig r;
  r.loop.attach(watchdog);
  r.loop.attach(log);
  r.step();
  r.step(4);
  r.step(4);
  LONGS_EQUAL(3, watchdog.kicks);
  LONGS_EQUAL(2, static_cast<long>(log.lines.size()));
  STRCMP_EQUAL("ntoa: waiting_for_drives -> operational", log.lines[0].c_str());
  STRCMP_EQUAL("ntoa: operational -> safe_stop (joint_stale, joint 4)", log.lines[1].c_str());
}

TEST(ControlLoop, ALateSampleIsAgedByItsCounterNotTakenAsFresh) {
  Rig r;
  r.step();
  r.step(3);  // joint 3 silent this cycle: bridged by prediction
  LONGS_EQUAL(1, r.loop.stale_joint_cycles());
  // Next cycle joint 3's frame arrives, but it is last cycle's sample (its counter says so).
  r.loop.begin_cycle();
  for (int j = 1; j <= 7; ++j) r.send_state(j, false, j == 3 ? 1 : 0);
  r.loop.finish_cycle(r.target, ntoa::Vector3<double>::Zero(), 1e-3);
  CHECK_TRUE(r.loop.state() == LoopState::operational);  // one cycle old is within the tolerance ...
  LONGS_EQUAL(2, r.loop.stale_joint_cycles());           // ... but it is not fresh
  // A sample older than the tolerance (here: a replayed frame, 5 cycles old, first after a reset so E2E
  // accepts its counter) is rejected as late, and the controller waits for a fresh one.
  r.loop.reset();
  r.loop.begin_cycle();
  for (int j = 1; j <= 7; ++j) r.send_state(j, false, j == 3 ? 5 : 0);
  r.loop.finish_cycle(r.target, ntoa::Vector3<double>::Zero(), 1e-3);
  LONGS_EQUAL(1, r.loop.rejected(ntoa::app::Reject::late));
  CHECK_TRUE(r.loop.state() == LoopState::waiting_for_drives);
}

// configure() checks every LoopConfig field before it changes anything: a refusal names the field, and the
// loop goes on as it was (here OPERATIONAL, commanding).
TEST(ControlLoop, ThePositionMarginIsCheckedOnItsBits) {
  for (double ok : {0.0, -0.0, 1e-300, 0.1, M_PI}) CHECK_TRUE(ntoa::app::within_zero_to_pi(ok));
  for (double bad : {-1e-300, -0.1, std::nextafter(M_PI, 4.0), HUGE_VAL, -HUGE_VAL, std::nan("")}) {
    CHECK_FALSE(ntoa::app::within_zero_to_pi(bad));
  }
}

TEST(ControlLoop, ConfigurationIsCheckedFieldByFieldAndARefusalChangesNothing) {
  using ntoa::app::LoopConfig;
  using ntoa::app::LoopConfigField;
  struct Case {
    void (*spoil)(LoopConfig&);
    LoopConfigField field;
  } cases[] = {
      {[](LoopConfig& c) { c.timing.period_us = 0; }, LoopConfigField::period_us},
      {[](LoopConfig& c) { c.timing.budget_us = 0; }, LoopConfigField::budget_us},
      {[](LoopConfig& c) { c.timing.max_consecutive_overruns = 0; }, LoopConfigField::max_consecutive_overruns},
      {[](LoopConfig& c) { c.max_missed_cycles = -1; }, LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.max_missed_cycles = ntoa::app::kMaxMissedCyclesLimit + 1; },
       LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.max_missed_cycles = 16; }, LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.position_margin_rad = -0.1; }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = std::nan(""); }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = HUGE_VAL; }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = std::nextafter(M_PI, 4.0); }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.controller_state_every = 0; }, LoopConfigField::controller_state_every},
      {[](LoopConfig& c) { c.controller_state_every = proto::kControllerStateEveryCycles - 1; },
       LoopConfigField::controller_state_every},
      {[](LoopConfig& c) { c.heartbeat_every = 0; }, LoopConfigField::heartbeat_every},
      {[](LoopConfig& c) { c.heartbeat_every = proto::kHeartbeatEveryCycles - 1; }, LoopConfigField::heartbeat_every},
      {[](LoopConfig& c) { c.nmt_start_every = proto::kNmtStartEveryCycles - 1; }, LoopConfigField::nmt_start_every},
      {[](LoopConfig& c) { c.nmt_start_every = -5; }, LoopConfigField::nmt_start_every},
  };
  Rig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ObstacleSet<double, 1> obstacles;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  for (const Case& c : cases) {
    LoopConfig bad;
    c.spoil(bad);
    CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, bad) ==
               ntoa::ConfigStatus::invalid_loop_config);
    STRCMP_EQUAL(to_string(c.field), to_string(r.loop.refused_field()));
    CHECK_TRUE(r.loop.state() == LoopState::operational);
    CHECK_FALSE(all_zero(r.step()));
  }
  LoopConfig widest;
  widest.max_missed_cycles = ntoa::app::kMaxMissedCyclesLimit;
  widest.timing.budget_us = 0xFFFFFFFFu;  // beyond the period: measures, never trips
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, widest) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(r.loop.refused_field() == LoopConfigField::none);
}

// The bus carries the arm's message table within 60 % in the worst case, or the loop is not configured: the
// 7-joint arm down to 992 us, an 8-joint arm (one more state frame, a 48-byte command) not at 1 kHz.
TEST(ControlLoop, APeriodTheBusCannotCarryForTheArmIsRefused) {
  using ntoa::app::LoopConfigField;
  ntoa::ObstacleSet<double, 1> obstacles;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  const proto::BusTiming bus{};
  Rig r;
  ntoa::app::LoopConfig config;
  config.timing.period_us = Loop::kMinPeriodUs - 1;
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, config) ==
             ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(r.loop.refused_field() == LoopConfigField::period_us_bus_load);
  CHECK(proto::worst_bus_load<7>(bus, config.timing.period_us) > proto::kMaxBusLoad);
  config.timing.period_us = Loop::kMinPeriodUs;
  CHECK(proto::worst_bus_load<7>(bus, config.timing.period_us) <= proto::kMaxBusLoad);
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, config) == ntoa::ConfigStatus::ok);

  // An 8-joint arm: the PA10's rows and a wrist roll.
  ntoa::RobotModel<double, 8, 4> eight;
  const auto pa10 = ntoa::RobotModel<double, 7, 4>(ntoa::pa10_model<double>());
  for (int i = 0; i < 7; ++i) {
    eight.dh[static_cast<std::size_t>(i)] = pa10.dh[static_cast<std::size_t>(i)];
    eight.joint_min_rad(i) = pa10.joint_min_rad(i);
    eight.joint_max_rad(i) = pa10.joint_max_rad(i);
  }
  eight.dh[7] = ntoa::dh_joint(0.0, 0.0, 0.05);
  eight.joint_min_rad(7) = -3;
  eight.joint_max_rad(7) = 3;
  eight.joint_velocity_max_radps.setConstant(2);
  eight.joint_acceleration_max_radps2.setConstant(10);
  eight.links = pa10.links;
  ntoa::app::ControlLoop<ntoa::RobotModel<double, 8, 4>, 1> loop8{r.controller_port, r.clock};
  CHECK_TRUE(loop8.configure(eight, params, obstacles, ntoa::app::LoopConfig{}) ==
             ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(loop8.refused_field() == LoopConfigField::period_us_bus_load);
  std::printf("\n  worst-case bus load at 1 kHz: 7 joints %.1f %%, 8 joints %.1f %% (shortest period %u us)",
              100 * proto::worst_bus_load<7>(bus), 100 * proto::worst_bus_load<8>(bus),
              static_cast<unsigned>(loop8.kMinPeriodUs));
  CHECK(proto::worst_bus_load<8>(bus) > proto::kMaxBusLoad);
  config.timing.period_us = loop8.kMinPeriodUs;
  CHECK_TRUE(loop8.configure(eight, params, obstacles, config) == ntoa::ConfigStatus::ok);
}

// One setting for both: with max_missed_cycles = 3 a drive may miss three cycles, and its next frame (alive
// counter advanced by 4) is accepted by E2E rather than refused as out of sequence.
TEST(ControlLoop, TheE2eWindowFollowsTheToleratedSampleAge) {
  ntoa::app::LoopConfig config;
  config.max_missed_cycles = 3;
  Rig r(config);
  r.step();
  for (int k = 0; k < 3; ++k) r.step(2);  // joint 2 silent three cycles: bridged
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  CHECK_FALSE(all_zero(r.step()));  // it answers again, four counts on
  LONGS_EQUAL(0, r.loop.rejected(ntoa::app::Reject::wrong_sequence));
  LONGS_EQUAL(0, r.loop.rejected_total());
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  for (int k = 0; k < 4; ++k) r.step(2);  // four misses are one too many
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
}

// Obstacles change between cycles without a reconfiguration; one that lands on a link makes the step unsafe
// (contact): the loop goes to SAFE_STOP with step_unsafe, says so once by EMCY and commands zero from then on.
TEST(ControlLoop, AnObstacleUpdatedOntoALinkStopsTheArm) {
  Rig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ObstacleSet<double, 1> far;
  far.add(ntoa::Obstacle<double>::sphere({1.5, 1.5, 1.5}, 0.1));
  CHECK_TRUE(r.loop.set_obstacles(far) == ntoa::ConfigStatus::ok);
  CHECK_FALSE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  const ntoa::Vector3<double> integral = r.loop.controller().integral_m_s();
  CHECK(integral.norm() > 0);
  // Refusals change nothing: an obstacle with a negative radius, a model with a NaN, while OPERATIONAL.
  auto broken = ntoa::Obstacle<double>::sphere({0, 0, 1}, 0.1);
  broken.radius_m = -1;
  CHECK_TRUE(r.loop.set_obstacle(0, broken) == ntoa::ConfigStatus::invalid_obstacle);
  auto bad_model = ntoa::pa10_model<double>();
  bad_model.dh[2].a_m = std::nan("");
  CHECK_TRUE(r.loop.configure(bad_model, ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}), far, {}) ==
             ntoa::ConfigStatus::invalid_model);
  CHECK_TRUE(r.loop.controller().integral_m_s() == integral);
  CHECK_FALSE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), r.theta, pose);
  const auto forearm = ntoa::link_segment_in_world(pose, ntoa::pa10_model<double>().links[2]);
  ntoa::ObstacleSet<double, 1> on_link;
  on_link.add(ntoa::Obstacle<double>::sphere(0.5 * (forearm.a_m + forearm.b_m), 0.05));
  CHECK_TRUE(r.loop.set_obstacles(on_link) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(all_zero(r.step()));
  CHECK_TRUE(r.loop.state() == LoopState::safe_stop);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::step_unsafe);
  CHECK_TRUE(r.loop.last_result().has(ntoa::StepCondition::contact));
  const auto* emcy = r.find(proto::kEmergencyBase + proto::kControllerNode);
  CHECK_TRUE(emcy != nullptr);
  LONGS_EQUAL(static_cast<int>(ntoa::app::FaultReason::step_unsafe), emcy->data[3]);
  CHECK_TRUE(all_zero(r.step()));
}

// A pose loop tracks the whole reference it is given: the command is the pose controller's for the same
// joints, q_d and omega_d (omega_d changes it); a reference that names no orientation is refused (FAULT).
TEST(ControlLoop, APoseLoopTracksTheOrientationItIsGivenAndRefusesNone) {
  RigOf<ntoa::kPoseTask> r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::fault);
  CHECK_TRUE(r.loop.fault() == ntoa::app::FaultReason::scheme_invalid);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), r.theta, pose);
  r.reference.orientation.desired = ntoa::quaternion_of(pose.end_effector_rotation());
  r.reference.orientation.angular_velocity_radps = ntoa::Vector3<double>(0, 0, 0.2);
  r.loop.reset();
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPoseTask> alone;
  CHECK_TRUE(alone.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                             {}) == ntoa::ConfigStatus::ok);
  ntoa::StepInput<double, 7, ntoa::kPoseTask> in{r.theta, ntoa::Vector3<double>::Zero(), ntoa::Vector3<double>::Zero()};
  ntoa::app::set_reference(in, r.reference);
  const auto with_omega = alone.evaluate(in, ntoa::Vector<double, 6>::Zero());
  in.orientation.desired_angular_velocity_radps.setZero();
  const auto without = alone.evaluate(in, ntoa::Vector<double, 6>::Zero());
  // The joints reach the loop as 2^-32 rad steps: the commands agree to that resolution.
  CHECK((r.loop.last_command() - with_omega.qd_radps).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((with_omega.qd_radps - without.qd_radps).cwiseAbs().maxCoeff() > 0.05);
}

// The damper mode's premise h xi / (d_i' - d_s) <= 1 (docs/math.md) at the configured period: xi 0.5 m/s over
// d_i' - d_s = 0.15 m allows periods up to 300 ms; a loop with the damper compiled in (the cell's) refuses
// 301 ms and takes 300 ms; the escape mode takes any period.
TEST(ControlLoop, ThePeriodTheDamperModeWouldOvershootAtIsRefused) {
  using ntoa::app::LoopConfigField;
  using ArmLoop = ntoa::cell::ArmLoop<double, 7>;
  Rig r;
  ArmLoop loop{r.controller_port, r.clock};
  const ntoa::cell::ArmControllerModel<double, 7> model = ntoa::cell::as_arm_model(ntoa::pa10_model<double>());
  ntoa::ObstacleSet<double, ntoa::cell::kMaxObstacles> obstacles;
  auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  params.avoidance = ntoa::AvoidanceMode::damper;
  params.damper = {0.5, 0.2, 0.05};
  ntoa::app::LoopConfig config;
  config.timing.period_us = 301000;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(loop.refused_field() == LoopConfigField::period_us_damper);
  config.timing.period_us = 300000;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::ok);
  params.avoidance = ntoa::AvoidanceMode::escape;
  config.timing.period_us = 0xFFFFFFFFu;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::ok);
}
