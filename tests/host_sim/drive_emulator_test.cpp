// SPDX-License-Identifier: Apache-2.0
// The drive emulator's command deadline: a period (SYNC to advance) counts as missed unless a valid command
// carrying that SYNC's counter arrived in it; a late command still acts but does not count for the period.
#include <cstring>

#include "dbc_file.hpp"
#include "recording_port.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/sim/drive_emulator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa;

class Master {
 public:
  explicit Master(hal::CanPort& port) : port_(port) {}
  void nmt_start() {
    hal::CanFrame f;
    f.id = protocol::kNmtId;
    f.length = protocol::kNmtBytes;
    f.data[0] = static_cast<std::uint8_t>(protocol::NmtCommand::start);
    f.data[1] = 0;
    port_.send(f);
  }
  void sync(std::uint8_t cycle) {
    std::uint8_t payload[protocol::kSyncBytes];
    protocol::encode_sync(cycle, payload);
    sync_protector_.protect(payload, sizeof payload);
    send(protocol::kSyncId, payload, sizeof payload);
  }
  void command(std::uint8_t cycle, double velocity_radps) { command_of<protocol::kJoints>(cycle, 1, velocity_radps); }
  // A JOINT_COMMAND of a Joints-joint arm with velocity_radps for `joint` (1-based) and zero for the others.
  template <int Joints>
  void command_of(std::uint8_t cycle, int joint, double velocity_radps) {
    protocol::JointCommandWireOf<Joints> w{};
    w.velocity_q28[joint - 1] = static_cast<std::int32_t>(velocity_radps * (1 << protocol::kCommandFractionBits));
    w.controller_state = 2;  // OPERATIONAL
    std::uint8_t payload[protocol::joint_command_bytes(Joints)];
    protocol::encode_joint_command<Joints>(w, payload);
    protocol::E2eLongProtector(protocol::kJointCommandId).protect(payload, sizeof payload, cycle);
    send(protocol::kJointCommandId, payload, sizeof payload);
  }

 private:
  void send(std::uint32_t id, const std::uint8_t* payload, std::size_t n) {
    port_.send(hal::make_frame(id, payload, n, true));
  }
  hal::CanPort& port_;
  protocol::E2eProtector sync_protector_{protocol::kSyncId};
};

}  // namespace

TEST_GROUP(DriveEmulator){};

TEST(DriveEmulator, CountsAPeriodWithoutItsCommandAsMissedAndStillActsOnALateOne) {
  hal::LoopbackBus<2, 16> bus;
  Master master(bus.port(0));
  sim::DriveEmulator drive(1, bus.port(1), 0.0, sim::DriveConfig{});
  drive.boot();
  master.nmt_start();
  drive.poll();
  CHECK(drive.nmt_state() == protocol::NmtState::operational);

  // One period: SYNC `cycle`, then (if command_cycle >= 0) the command carrying command_cycle, then the axis moves.
  const auto period = [&](std::uint8_t cycle, int command_cycle, double velocity_radps) {
    master.sync(cycle);
    drive.poll();
    if (command_cycle >= 0) master.command(static_cast<std::uint8_t>(command_cycle), velocity_radps);
    drive.poll();
    drive.advance(1e-3, 0.0);
  };
  period(0, 0, 0.5);  // in time
  LONGS_EQUAL(0, drive.counters().commands_missed);
  DOUBLES_EQUAL(0.5, drive.velocity_rad_s(), 1e-6);
  period(1, -1, 0.0);  // no command at all
  LONGS_EQUAL(1, drive.counters().commands_missed);
  period(2, 1, -0.25);  // period 1's command arrives after SYNC 2 (late); period 2's own never comes
  LONGS_EQUAL(2, drive.counters().commands_missed);
  DOUBLES_EQUAL(-0.25, drive.velocity_rad_s(), 1e-6);  // a late command still acts
  period(3, 3, 0.125);                                 // in time again
  LONGS_EQUAL(2, drive.counters().commands_missed);
}

// Every frame a drive sends (boot-up heartbeat, states, heartbeats) has a legal CAN length and the length
// docs/ntoa.dbc gives its id.
TEST(DriveEmulator, EveryFrameItSendsHasTheDbcLength) {
  const auto dbc = test::project_dbc();
  hal::LoopbackBus<2, 64> bus;
  test::RecordingPort master_port(bus.port(0));  // what the master and the drive try to send, before the bus judges it
  test::RecordingPort drive_port(bus.port(1));
  Master master(master_port);
  sim::DriveEmulator drive(3, drive_port, 0.25, sim::DriveConfig{});
  drive.boot();
  master.nmt_start();
  drive.poll();
  long states = 0, heartbeats = 0;
  hal::CanFrame f;
  for (int k = 0; k < 300; ++k) {
    master.sync(static_cast<std::uint8_t>(k));
    drive.poll();
    master.command(static_cast<std::uint8_t>(k), 0.1);
    drive.poll();
    drive.advance(1e-3, 0.0);
    while (bus.port(0).receive(f) == hal::CanStatus::ok) {
    }
  }
  for (const auto* sent : {&drive_port.sent, &master_port.sent}) {
    for (const auto& frame : *sent) {
      const std::string problem = test::frame_length_problem(dbc, frame);
      if (!problem.empty()) FAIL(problem.c_str());
      states += frame.id == protocol::kJointStateBase + 3;
      heartbeats += frame.id == protocol::kHeartbeatBase + 3;
    }
  }
  CHECK(states >= 299);
  CHECK(heartbeats >= 1);
  CHECK(drive.counters().commands_accepted >= 299);  // the 32-byte commands were accepted
}

namespace {

// The last drive of a J-joint arm on its own bus with a master, started (NMT) and polled once.
struct LastDriveOf {
  explicit LastDriveOf(int joints) : drive(joints, bus.port(1), 0.0, config_of(joints)) {
    drive.boot();
    master.nmt_start();
    drive.poll();
  }
  static sim::DriveConfig config_of(int joints) {
    sim::DriveConfig c;
    c.arm_joints = joints;
    return c;
  }
  hal::LoopbackBus<2, 16> bus;
  Master master{bus.port(0)};
  sim::DriveEmulator drive;
};

}  // namespace

// A drive reads its own slot of the command of its arm's joint count: another length is ignored, and a
// command of the same frame length for another joint count fails the CRC over the payload it expects.
TEST(DriveEmulator, FollowsItsSlotInTheCommandOfItsArmsJointCount) {
  LastDriveOf eighth(8);
  Master& master = eighth.master;
  sim::DriveEmulator& drive = eighth.drive;
  master.sync(0);
  master.command_of<8>(0, 8, 0.5);  // 2 + 32 bytes in a 48-byte frame
  drive.poll();
  LONGS_EQUAL(1, drive.counters().commands_accepted);
  drive.advance(0.1, 0.0);
  DOUBLES_EQUAL(0.05, drive.position_rad(), 1e-12);
  master.sync(1);
  master.command_of<7>(1, 7, 0.5);  // a 7-joint arm's 32-byte frame: not this drive's, not even counted
  drive.poll();
  LONGS_EQUAL(1, drive.counters().commands_accepted);
  LONGS_EQUAL(0, drive.counters().wrong_crc);
  master.command_of<8>(1, 8, -0.5);
  drive.poll();
  LONGS_EQUAL(2, drive.counters().commands_accepted);
  drive.advance(0.1, 0.0);
  DOUBLES_EQUAL(0.0, drive.position_rad(), 1e-12);

  // 6 and 7 joints share the 32-byte frame: a 6-joint arm's drive takes a 7-joint command for corrupt.
  LastDriveOf sixth(6);
  sixth.master.sync(0);
  sixth.master.command_of<7>(0, 6, 0.5);
  sixth.drive.poll();
  LONGS_EQUAL(0, sixth.drive.counters().commands_accepted);
  LONGS_EQUAL(1, sixth.drive.counters().wrong_crc);
  sixth.master.command_of<6>(0, 6, 0.5);
  sixth.drive.poll();
  LONGS_EQUAL(1, sixth.drive.counters().commands_accepted);

  // Joint 8 of a drive configured for a 7-joint arm has no slot: it never follows.
  sim::DriveEmulator stray(8, eighth.bus.port(1), 0.0, sim::DriveConfig{});
  stray.boot();
  master.nmt_start();
  master.sync(2);
  master.command_of<7>(2, 7, 0.5);
  stray.poll();
  LONGS_EQUAL(0, stray.counters().commands_accepted);
}
