// SPDX-License-Identifier: Apache-2.0
// The soak's judge against what the firmware's receive side really does (docs/reliability.md). A 4-bit
// alive counter makes a frame after a gap "out of sequence" (the checker resynchronises and refuses that
// frame, whatever order the frames of the cycle came in) or, after a gap of 16 frames, "repeated" (no
// duplicate involved): the judge must tell these from the faults it injected, and still flag a frame
// that goes missing or is seen twice for no such reason.
#include <cmath>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/sim/cycle_rig.hpp"
#include "ntoa/sim/receive_tap.hpp"
#include "ntoa/sim/soak_judge.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "fake_clock.hpp"
#include "joint_state_ids.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa;
using Loop = app::ControlLoop<ntoa::Pa10Model<double>, 1>;

struct LoopCounts final : sim::E2eCountSource {
  const Loop* loop = nullptr;
  sim::E2eCounts e2e_counts() const override {
    return {loop->rejected(app::Reject::repeated), loop->rejected(app::Reject::wrong_sequence),
            loop->rejected(app::Reject::wrong_crc), loop->rejected(app::Reject::out_of_range)};
  }
};

constexpr std::array<std::uint32_t, 7> kStateIds = test::joint_state_ids<7>();

sim::ReceiveTap& attached(sim::ReceiveTap& tap, hal::CanPort& port) {
  tap.attach(port, kStateIds.data(), 7);
  return tap;
}

// The controller reading the bus through a tap; the test plays the seven drives.
struct Rig {
  hal::LoopbackBus<2, 64> bus;
  test::FakeClock clock{10};
  sim::ReceiveTap tap;
  Loop loop{attached(tap, bus.port(0)), clock};
  hal::CanPort& drives = bus.port(1);
  LoopCounts counts;
  long cycle = 0;

  Rig() {
    counts.loop = &loop;
    tap.set_source(counts);
    ObstacleSet<double, 1> obstacles;
    CHECK_TRUE(loop.configure(pa10_model<double>(), SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}), obstacles,
                              app::LoopConfig{}) == ConfigStatus::ok);
  }

  hal::CanFrame state(int joint, double position_rad = 0.1) const {
    std::uint8_t p[protocol::kJointStateBytes];
    protocol::encode_joint_state({std::llround(std::ldexp(position_rad, protocol::kPositionFractionBits)), 0}, p);
    protocol::E2eProtector(static_cast<std::uint16_t>(0x180 + joint))
        .protect(p, sizeof p, static_cast<std::uint8_t>(loop.cycles() & 0x0Fu));
    return hal::make_frame(static_cast<std::uint32_t>(0x180 + joint), p, sizeof p, true);
  }

  // One cycle in which the drives send the states of `joints` (1-based), in that order.
  void run(std::initializer_list<int> joints) {
    tap.begin_cycle(cycle++);
    loop.begin_cycle();
    for (int j : joints) drives.send(state(j));
    finish();
  }
  void run_all() { run({1, 2, 3, 4, 5, 6, 7}); }
  void finish() {
    loop.finish_cycle(Vector3<double>(0.5, 0, 0.5), Vector3<double>::Zero(), 1e-3);
    tap.settle();
    hal::CanFrame f;
    while (drives.receive(f) == hal::CanStatus::ok) {
    }
  }
  sim::CycleView view() const {
    sim::CycleView v;
    v.joints = 7;
    for (int j = 0; j < 7; ++j) {
      v.sample_age[static_cast<std::size_t>(j)] = loop.sample_age(j);
      v.state_verdict[static_cast<std::size_t>(j)] = tap.verdict(j);
    }
    return v;
  }
};

sim::FrameFaults reorder_within_the_cycle(int joint0) {
  sim::FrameFaults f;
  f.state[static_cast<std::size_t>(joint0)] = sim::FaultClass::reorder;  // released before the controller read
  return f;
}

}  // namespace

TEST_GROUP(SoakJudge){};

// Found by the soak (seed 1, cycle 499645; seed 2, cycle 61918): the first answers after a bus-off window
// or two lost SYNCs are out of sequence, so every joint's is refused; one of them had been reordered.
TEST(SoakJudge, AReorderWithinTheCycleOfAResynchronisationIsHiddenNotMissing) {
  Rig rig;
  for (int k = 0; k < 5; ++k) rig.run_all();
  for (int k = 0; k < 3; ++k) rig.run({});  // a gap: no drive answers
  rig.run({2, 1, 3, 4, 5, 6, 7});           // joint 1 reordered behind joint 2, both before the read
  CHECK_TRUE(rig.tap.verdict(0) == sim::E2eVerdict::wrong_sequence);
  CHECK_TRUE(rig.loop.sample_age(0) > 0);
  sim::Soak s;
  sim::judge_frame_faults(reorder_within_the_cycle(0), rig.view(), 8, s);
  LONGS_EQUAL(0, s.violations);
  LONGS_EQUAL(1, s.classes[sim::SoakFault::reorder].masked);

  rig.run({2, 1, 3, 4, 5, 6, 7});  // the next cycle: in sequence again, the reorder changes nothing
  sim::judge_frame_faults(reorder_within_the_cycle(0), rig.view(), 9, s);
  LONGS_EQUAL(0, s.violations);
  LONGS_EQUAL(1, s.classes[sim::SoakFault::reorder].harmless);

  sim::CycleView lost = rig.view();  // a reordered frame missing although the checker took it: still a violation
  lost.sample_age[0] = 1;
  sim::judge_frame_faults(reorder_within_the_cycle(0), lost, 10, s);
  LONGS_EQUAL(1, s.violations);
}

// Found by the soak (seed 1: 8,911 repeats against 8,903 duplicates): silences and bus-off windows of 15,
// 31, ... cycles end in a counter equal to the last one taken, and an out-of-range state whose drive frame
// was dropped leaves no repeat behind.
TEST(SoakJudge, EveryRepeatedRejectHasItsCause) {
  Rig rig;
  for (int k = 0; k < 3; ++k) rig.run_all();
  rig.run({1, 2, 3, 3, 4, 5, 6, 7});  // joint 3's frame duplicated: both copies back to back
  LONGS_EQUAL(1, rig.tap.tally().copies_rejected);

  for (int k = 0; k < 15; ++k) rig.run({2, 3, 4, 5, 6, 7});  // joint 1 silent 15 cycles: 16 counter steps
  rig.run_all();
  LONGS_EQUAL(1, rig.tap.tally().wrapped);
  CHECK_TRUE(rig.tap.verdict(0) == sim::E2eVerdict::repeated);

  rig.tap.begin_cycle(rig.cycle++);  // a crafted out-of-range state with joint 5's counter before its own
  rig.loop.begin_cycle();
  rig.drives.send(rig.state(5, 9.0));
  for (int j = 1; j <= 7; ++j) rig.drives.send(rig.state(j));
  rig.finish();
  LONGS_EQUAL(1, rig.tap.tally().after_crafted);

  for (int k = 0; k < 3; ++k) rig.run({1, 3, 4, 5, 6, 7});  // joint 2 silent, then its first frame duplicated
  rig.run({1, 2, 2, 3, 4, 5, 6, 7});
  LONGS_EQUAL(1, rig.tap.tally().copies_after_resync);

  LONGS_EQUAL(2, rig.tap.tally().copies);
  LONGS_EQUAL(0, rig.tap.tally().unexplained);
  LONGS_EQUAL(rig.loop.rejected(app::Reject::repeated), rig.tap.tally().repeats);
  LONGS_EQUAL(3, rig.tap.tally().repeats);  // one of them a duplicate

  rig.run({1, 2, 3, 4, 5, 6, 7, 4});  // a frame delivered twice, not back to back: no cause the E2E design has
  LONGS_EQUAL(1, rig.tap.tally().unexplained);
}

// Found by the soak (a UR5e, seed 2, cycle 977470): the first SYNC after a bus-off window is out of sequence,
// so every drive refuses it while its checker resynchronises and cannot match that cycle's command to a
// period; that command had been reordered within its cycle. Drives and loop as the soak runs them.
TEST(SoakJudge, ACommandInTheCycleTheDrivesResynchroniseIsHiddenNotMissed) {
  sim::SettableClock clock;
  sim::CycleRig<Pa10Model<double>, 1> rig{clock};
  ObstacleSet<double, 1> obstacles;
  CHECK_TRUE(rig.loop().configure(pa10_model<double>(), SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                                  obstacles, app::LoopConfig{}) == ConfigStatus::ok);
  rig.boot_drives(paper_initial_joints(), pa10_model<double>().joint_velocity_max_radps, sim::DriveConfig{});
  long cycle = 0;
  const auto run = [&] {
    clock.set_us(static_cast<std::uint64_t>(cycle++) * 1000u);
    rig.cycle({paper_circle().position_m(0.0), Vector3<double>::Zero()}, 1e-3);
    rig.advance(1e-3, Vector<double, 7>::Zero());  // each drive's deadline check for the period
  };
  for (int k = 0; k < 50; ++k) run();
  CHECK_TRUE(rig.drive(0).nmt_state() == protocol::NmtState::operational);
  rig.bus().set_bus_state(hal::BusState::bus_off);
  for (int k = 0; k < 76; ++k) run();  // the soak's window: the SYNC counter moves on by 12 (mod 16)
  rig.bus().set_bus_state(hal::BusState::error_active);
  std::array<long, 7> missed{}, resynced{};
  for (int j = 0; j < 7; ++j) {
    missed[static_cast<std::size_t>(j)] = rig.drive(j).counters().commands_missed;
    resynced[static_cast<std::size_t>(j)] = rig.drive(j).counters().wrong_sequence;
  }
  run();  // the bus is back: SYNC and command go out, every drive refuses the SYNC
  sim::CycleView v;
  v.joints = 7;
  for (int j = 0; j < 7; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    v.drive_operational[jj] = rig.drive(j).nmt_state() == protocol::NmtState::operational;
    v.missed_delta[jj] = rig.drive(j).counters().commands_missed - missed[jj];
    v.drive_resynchronised[jj] = rig.drive(j).counters().wrong_sequence > resynced[jj];
    CHECK_TRUE(v.drive_operational[jj]);
    CHECK_TRUE(v.missed_delta[jj] > 0);
    CHECK_TRUE(v.drive_resynchronised[jj]);
  }
  sim::FrameFaults reordered_command;
  reordered_command.command = sim::FaultClass::reorder;
  sim::Soak s;
  sim::judge_frame_faults(reordered_command, v, cycle, s);
  LONGS_EQUAL(0, s.violations);
  LONGS_EQUAL(1, s.classes[sim::SoakFault::reorder].masked);

  v.drive_resynchronised.fill(false);  // one drive's resynchronisation explains its own miss, not the others'
  v.drive_resynchronised[0] = true;
  sim::judge_frame_faults(reordered_command, v, cycle, s);
  LONGS_EQUAL(1, s.violations);
  v.drive_resynchronised[0] = false;  // missed by every drive for no such reason: a violation
  sim::judge_frame_faults(reordered_command, v, cycle, s);
  LONGS_EQUAL(2, s.violations);
  v.joints = 0;  // a view that names no joints cannot be judged
  sim::judge_frame_faults(sim::FrameFaults{}, v, cycle, s);
  LONGS_EQUAL(3, s.violations);
}
