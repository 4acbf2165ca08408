// SPDX-License-Identifier: Apache-2.0
// The control loop's obstacles from the perception's OBSTACLE_UPDATE frames (app/cell_inputs.hpp): a perceived
// obstacle predicted at its velocity (against p + v t), a silent or never-speaking perception that reduces the
// speed and then stops the arm, and the configured fixtures an update may not move.
#include <cmath>
#include <cstdio>

#include "cell_rig.hpp"

using namespace ntoa::test::cell_rig;

TEST_GROUP(CellObstacles){};

// Perception at 50 Hz reports a point moving at 0.3 m/s, each update measured 2 ms before the SYNC it
// names: between updates the loop's obstacle is p + v (t - stamp), against the closed form of the true
// motion (the updates carry it exactly, to the wire's rounding). Then perception falls silent: beyond
// obstacle_age_limit_us the speed is reduced (every joint within the fraction of its limit), beyond
// obstacle_timeout_us the loop latches SAFE_STOP (obstacle_stale), each in the first cycle past its age.
TEST(CellObstacles, APerceivedObstacleIsPredictedThenItsSilenceReducesSpeedThenStops) {
  auto perceived = policy();
  perceived.perceived_slots = 1;
  CellRig r(perceived);
  r.step();
  const V3 p0(0.3, 0.6, 0.2), v(0, -0.3, 0);
  const auto truth = [&](double t_s) { return V3(p0 + t_s * v); };
  double worst = 0, fastest = 0;
  std::uint64_t last_stamp = 0;
  for (int k = 0; k < 400; ++k) {
    if (r.now_us() % 20000 == 0) {
      last_stamp = r.now_us() - 2000;
      proto::ObstacleUpdateWire w = r.point_update(truth(static_cast<double>(last_stamp) * 1e-6), v);
      w.offset_us = -2000;
      r.send_obstacle(w);
    }
    r.swing_planner();
    r.step();
    if (r.cell.obstacle_updates_accepted() > 0) {
      const double t = static_cast<double>(r.loop.cycles() - 1) * 1e-3;  // the step's time
      worst = std::max(worst, (r.loop.controller().obstacles()[0].edges[0].a_m - truth(t)).norm());
    }
    if (r.cell.setpoints_accepted() > 0) CHECK_TRUE(r.loop.cell_verdict() == CellVerdict::go);
    fastest = std::max(fastest, r.worst_ratio);
  }
  CHECK(fastest >
        1.2 * policy().reduced_speed_fraction);  // at full speed the swing takes more than the reduced fraction
  std::printf("\n  perceived point at 0.3 m/s, 50 Hz updates: max |predicted - true| = %.2e m", worst);
  CHECK(worst <= std::sqrt(3.0) * std::ldexp(1.0, -29) + 1e-15);
  const auto p = policy();
  const auto run = r.until_stopped(400);
  const long reduced_at = run.reduced_at, stopped_at = run.stopped_at;
  const double fastest_reduced = run.fastest_reduced;
  LONGS_EQUAL(static_cast<long>((last_stamp + p.obstacle_age_limit_us) / kPeriodUs + 1), reduced_at);
  LONGS_EQUAL(static_cast<long>((last_stamp + p.obstacle_timeout_us) / kPeriodUs + 1), stopped_at);
  CHECK_TRUE(r.loop.fault() == FaultReason::obstacle_stale);
  // The cap held, and it was what limited the command (the swing asked for more).
  CHECK(fastest_reduced <= p.reduced_speed_fraction * (1 + 1e-12));
  CHECK(fastest_reduced >= p.reduced_speed_fraction * (1 - 1e-9));
  std::printf("; silent from %.3f s: reduced speed at %.3f s, SAFE_STOP at %.3f s",
              static_cast<double>(last_stamp) * 1e-6, static_cast<double>(reduced_at) * 1e-3,
              static_cast<double>(stopped_at) * 1e-3);
  std::printf("; max |qd_j| / qd_max_j %.3f before, %.3f while reduced", fastest, fastest_reduced);
}

// A perception that never reports a slot it owns: the slot ages from the loop's entry into OPERATIONAL
// (cycle 0), so the speed is reduced in the first cycle past 100 ms and the loop stops past 300 ms.
TEST(CellObstacles, APerceptionThatNeverReportsStopsTheArm) {
  auto perceived = policy();
  perceived.perceived_slots = 1;
  CellRig r(perceived);
  const auto run = r.until_stopped(400);
  LONGS_EQUAL(101, run.reduced_at);
  LONGS_EQUAL(301, run.stopped_at);
  CHECK_TRUE(r.loop.fault() == FaultReason::obstacle_stale);
  LONGS_EQUAL(0, r.cell.obstacle_updates_accepted());
}

// A policy that names its perceived slots keeps the others as configured fixtures: an update for one is
// refused (unknown_slot) and the obstacle stays where configure() put it.
TEST(CellObstacles, AnUpdateForAFixtureSlotIsRefused) {
  auto p = policy();
  p.perceived_slots = 2u;  // slot 1 only: slot 0 is a fixture
  CellRig r(p);
  r.step();
  const V3 configured = r.loop.controller().obstacles()[0].edges[0].a_m;
  r.send_obstacle(r.point_update(V3(0.3, 0.6, 0.2), V3::Zero()));
  r.step();
  LONGS_EQUAL(1, r.cell.rejected(CellReject::unknown_slot));
  LONGS_EQUAL(0, r.cell.obstacle_updates_accepted());
  CHECK((r.loop.controller().obstacles()[0].edges[0].a_m - configured).norm() == 0.0);
}
