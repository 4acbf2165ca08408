// SPDX-License-Identifier: Apache-2.0
// The control loop and its drives' samples (JOINT_STATE through the loopback bus): no command before every drive
// is fresh, a silenced joint trips SAFE_STOP after the tolerated misses and stays stopped until reset, corrupt and
// late frames are counted and never used, and the E2E window follows the tolerated sample age.
#include "loop_rig.hpp"

using namespace ntoa::test::loop_rig;

TEST_GROUP(LoopDriveSamples){};

TEST(LoopDriveSamples, NoCommandBeforeEveryDriveIsFresh) {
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

TEST(LoopDriveSamples, SilencedJointTripsSafeStopAfterTheToleratedMiss) {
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

TEST(LoopDriveSamples, CorruptFramesAreCountedAndNeverUsed) {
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

TEST(LoopDriveSamples, ALateSampleIsAgedByItsCounterNotTakenAsFresh) {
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

// One setting for both: with max_missed_cycles = 3 a drive may miss three cycles, and its next frame (alive
// counter advanced by 4) is accepted by E2E rather than refused as out of sequence.
TEST(LoopDriveSamples, TheE2eWindowFollowsTheToleratedSampleAge) {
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
