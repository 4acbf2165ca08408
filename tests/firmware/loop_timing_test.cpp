// SPDX-License-Identifier: Apache-2.0
// The control loop's cycle timing (app/cycle_timing.hpp): lateness and compute-time histograms, and repeated
// overruns of the budget that trip SAFE_STOP.
#include "loop_rig.hpp"

using namespace ntoa::test::loop_rig;

TEST_GROUP(LoopTiming){};

TEST(LoopTiming, RepeatedOverrunsTripSafeStop) {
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

TEST(LoopTiming, TimingKeepsLatenessAndComputeHistograms) {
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
