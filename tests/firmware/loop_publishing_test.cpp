// SPDX-License-Identifier: Apache-2.0
// What the control loop tells the world: every frame it sends at its DBC length, NMT start, heartbeat,
// CONTROLLER_STATE and one EMCY per stop, a watchdog kick every cycle and a log line per transition.
#include <string>
#include <vector>

#include "dbc_file.hpp"
#include "loop_rig.hpp"

using namespace ntoa::test::loop_rig;

TEST_GROUP(LoopPublishing){};

// Every frame the controller sends (SYNC, command, controller state, heartbeat, EMCY on a safe stop) has a
// legal CAN length and the length docs/ntoa.dbc gives its id.
TEST(LoopPublishing, EveryFrameItSendsHasTheDbcLength) {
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

TEST(LoopPublishing, PublishesNmtHeartbeatControllerStateAndEmergency) {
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

TEST(LoopPublishing, KicksTheWatchdogEveryCycleAndLogsTransitions) {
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
