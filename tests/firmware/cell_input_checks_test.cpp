// SPDX-License-Identifier: Apache-2.0
// What the cell's inputs refuse (app/cell_inputs.hpp): every malformed TASK_SETPOINT and OBSTACLE_UPDATE frame
// counted by its reason without changing anything, and a staleness policy that cannot judge, which faults the loop.
#include "cell_rig.hpp"

using namespace ntoa::test::cell_rig;

TEST_GROUP(CellInputChecks){};

// Every malformed cell frame is refused, counted under its reason, and leaves the obstacle where it was.
TEST(CellInputChecks, EveryMalformedFrameIsCountedByReasonAndChangesNothing) {
  CellRig r;
  r.step();
  const V3 p(0.3, 0.6, 0.2);
  const auto send_then_step = [&](const proto::ObstacleUpdateWire& w, std::size_t length = proto::kObstacleUpdateBytes,
                                  bool corrupt = false) {
    r.send_obstacle(w, length, corrupt);
    r.step();
  };
  send_then_step(r.point_update(p, V3::Zero()));
  LONGS_EQUAL(1, r.cell.obstacle_updates_accepted());
  const V3 held = r.loop.controller().obstacles()[0].edges[0].a_m;
  const V3 elsewhere(0.5, 0.5, 0.5);
  proto::ObstacleUpdateWire w = r.point_update(elsewhere, V3::Zero());
  send_then_step(w, 32);
  LONGS_EQUAL(1, r.cell.rejected(CellReject::wrong_length));
  send_then_step(w, proto::kObstacleUpdateBytes, true);
  LONGS_EQUAL(1, r.cell.rejected(CellReject::wrong_crc));
  w.slot = 1;  // the loop has one obstacle
  send_then_step(w);
  LONGS_EQUAL(1, r.cell.rejected(CellReject::unknown_slot));
  w = r.point_update(elsewhere, V3::Zero());
  w.shape = static_cast<std::uint8_t>(ntoa::ObstacleKind::window);
  send_then_step(w);
  w.shape = 9;
  send_then_step(w);
  w = r.point_update(elsewhere, V3::Zero());
  w.b_q28[0] += 1;  // a point whose ends differ
  send_then_step(w);
  LONGS_EQUAL(3, r.cell.rejected(CellReject::wrong_shape));
  w = r.point_update(elsewhere, V3::Zero());
  w.shape = static_cast<std::uint8_t>(ntoa::ObstacleKind::sphere);
  w.radius_q28 = -1;
  send_then_step(w);
  w.radius_q28 = ntoa::protocol::cell_wire_q28(2.5);
  send_then_step(w);
  w = r.point_update(elsewhere, V3(0, 6, 0));  // faster than max_obstacle_speed_mps
  send_then_step(w);
  LONGS_EQUAL(3, r.cell.rejected(CellReject::out_of_range));
  w = r.point_update(elsewhere, V3::Zero());
  w.offset_us = -30000;  // measured before the loop started
  send_then_step(w);
  w = r.point_update(elsewhere, V3::Zero());
  w.offset_us = 500;  // measured after the cycle it arrives in
  send_then_step(w);
  LONGS_EQUAL(5, r.cell.rejected(CellReject::out_of_range));
  w = r.point_update(elsewhere, V3::Zero());
  w.offset_us = static_cast<std::int16_t>(-static_cast<long>(r.now_us() - kPeriodUs) -
                                          100);  // before the slot's update (cycle 1)
  send_then_step(w);
  LONGS_EQUAL(1, r.cell.rejected(CellReject::refused_update));
  for (int k = 0; k < 20; ++k) r.step();
  w = r.point_update(elsewhere, V3::Zero());
  w.sync_cycle =
      static_cast<std::uint8_t>((r.loop.cycles() - ntoa::app::kMaxSyncAgeCycles - 1) & 0xFFu);  // too old a SYNC
  send_then_step(w);
  w.sync_cycle = static_cast<std::uint8_t>((r.loop.cycles() + 3) & 0xFFu);  // a SYNC not yet sent
  send_then_step(w);
  LONGS_EQUAL(2, r.cell.rejected(CellReject::stale_sync));
  LONGS_EQUAL(1, r.cell.obstacle_updates_accepted());
  CHECK_TRUE(r.loop.controller().obstacles()[0].edges[0].a_m == held);
  // A repeated frame (the same counter) and a jump of the counter.
  std::uint8_t b[proto::kObstacleUpdateBytes];
  proto::encode_obstacle_update(r.point_update(elsewhere, V3::Zero()), b);
  r.perception.protect(b, sizeof b, 200);
  r.cell_port.send(ntoa::hal::make_frame(proto::kObstacleUpdateId, b, sizeof b, true));
  r.cell_port.send(ntoa::hal::make_frame(proto::kObstacleUpdateId, b, sizeof b, true));
  r.step();
  LONGS_EQUAL(1, r.cell.rejected(CellReject::wrong_sequence));  // 200 after the last counter: beyond the window
  LONGS_EQUAL(0, r.cell.rejected(CellReject::repeated));        // the second resynchronised the stream: accepted
  LONGS_EQUAL(2, r.cell.obstacle_updates_accepted());
  r.cell_port.send(ntoa::hal::make_frame(proto::kObstacleUpdateId, b, sizeof b, true));
  r.step();
  LONGS_EQUAL(1, r.cell.rejected(CellReject::repeated));
  // Setpoints: a zero lead, a knot outside the workspace, one out of sequence.
  r.send_setpoint(5, 0, r.tool0, V3::Zero());
  r.step();
  LONGS_EQUAL(6, r.cell.rejected(CellReject::out_of_range));  // the obstacles' five and this
  r.send_setpoint(6, 10000, V3(3, 0, 0), V3::Zero());
  r.step();
  LONGS_EQUAL(1, r.cell.setpoint_rejected(ntoa::SetpointReject::out_of_workspace));
  r.send_setpoint(7, 10000, r.tool0, V3::Zero());
  r.step();
  r.send_setpoint(7, 20000, r.tool0, V3::Zero());
  r.step();
  LONGS_EQUAL(1, r.cell.setpoint_rejected(ntoa::SetpointReject::out_of_sequence));
  LONGS_EQUAL(1, r.cell.setpoints_accepted());
}

// A policy that cannot judge (here: a negative reduced-speed fraction) is refused when the loop would use it: FAULT.
TEST(CellInputChecks, AnInvalidPolicyFaultsTheLoop) {
  auto bad = policy();
  bad.reduced_speed_fraction = -0.5;
  CellRig r(bad);
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::fault);
  CHECK_TRUE(r.loop.fault() == FaultReason::scheme_invalid);
  CHECK(r.loop.last_command().isZero(0));
}
