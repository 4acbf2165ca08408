// SPDX-License-Identifier: Apache-2.0
// The control loop with its path and obstacles from the bus (app/cell_inputs.hpp): a planner's setpoints
// at 100 Hz are followed (the reference against the closed form of the planner's path), a silent planner
// brings the tool to rest and the loop to SAFE_STOP at the documented time, a perception system's obstacle
// is predicted at its velocity (against p + v t), a silent perception reduces the speed and then stops,
// and every malformed frame is counted by reason and changes nothing.
#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "fake_clock.hpp"
#include "joint_state_ids.hpp"

#include <cmath>
#include <cstdio>

#include <CppUTest/TestHarness.h>

namespace {

using Loop = ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1>;
using Cell = Loop::Cell;
using ntoa::app::CellReject;
using ntoa::app::CellVerdict;
using ntoa::app::FaultReason;
using ntoa::app::LoopState;
using V3 = ntoa::Vector3<double>;
namespace proto = ntoa::protocol;

constexpr std::uint32_t kPeriodUs = 1000;
constexpr double kH = 1e-3;

void put(const V3& v, std::int32_t (&out)[3]) {
  for (int i = 0; i < 3; ++i) out[i] = ntoa::protocol::cell_wire_q28(v(i));
}

ntoa::app::CellPolicy<double> policy() {
  ntoa::app::CellPolicy<double> p;
  p.setpoints = {0.5, 5.0, V3(-2, -2, -2), V3(2, 2, 2)};
  return p;
}

// The PA10's loop on a loopback bus with ideal drives (theta += h qd), a planner and a perception node.
struct CellRig {
  ntoa::hal::LoopbackBus<2, 64> bus;
  ntoa::test::FakeClock clock{10};
  ntoa::hal::CanPort& cell_port = bus.port(1);
  Loop loop{bus.port(0), clock};
  Cell cell;
  std::array<proto::E2eProtector, 7> states = ntoa::test::joint_state_protectors<7>();
  proto::E2eLongProtector planner{proto::kTaskSetpointId}, perception{proto::kObstacleUpdateId};
  ntoa::Vector<double, 7> theta;
  V3 tool0;
  double worst_ratio = 0;  // max_j |qd_j| / qd_max_j of the last step's command

  explicit CellRig(const ntoa::app::CellPolicy<double>& p = policy()) : cell(p) {
    theta << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
    tool0 = tool();
    ntoa::ObstacleSet<double, 1> obstacles;
    obstacles.add(ntoa::Obstacle<double>::point(V3(2, 2, 2)));  // far away until perception reports it
    ntoa::app::LoopConfig config;
    config.timing.period_us = kPeriodUs;
    CHECK_TRUE(loop.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                              obstacles, config) == ntoa::ConfigStatus::ok);
  }
  V3 tool() const {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(ntoa::pa10_model<double>(), theta, pose);
    return pose.end_effector_m();
  }
  std::uint64_t now_us() const { return loop.cycles() * kPeriodUs; }

  void send_setpoint(std::uint16_t sequence, std::uint16_t lead_us, const V3& p, const V3& v) {
    proto::TaskSetpointWire w;
    w.sync_cycle = static_cast<std::uint8_t>(loop.cycles() & 0xFFu);
    w.sequence = sequence;
    w.lead_us = lead_us;
    put(p, w.position_q28);
    put(v, w.velocity_q28);
    std::uint8_t b[proto::kTaskSetpointBytes];
    proto::encode_task_setpoint(w, b);
    planner.protect(b, sizeof b);
    cell_port.send(ntoa::hal::make_frame(proto::kTaskSetpointId, b, sizeof b, true));
  }
  proto::ObstacleUpdateWire point_update(const V3& p, const V3& v) const {
    proto::ObstacleUpdateWire w;
    w.sync_cycle = static_cast<std::uint8_t>(loop.cycles() & 0xFFu);
    w.shape = static_cast<std::uint8_t>(ntoa::ObstacleKind::point);
    put(p, w.a_q28);
    put(p, w.b_q28);
    put(v, w.velocity_q28);
    return w;
  }
  // A planner that swings the tool along x from where it started, from rest: 0.05 (1 - cos 6t) m, up to
  // 0.3 m/s and 1.8 m/s^2 (every 10 ms, the knot 10 ms ahead; t = 0 when the loop's clock is 0).
  void swing_planner() {
    if (now_us() % 10000 != 0) return;
    const double t = static_cast<double>(now_us() + 10000) * 1e-6 - 0.01;
    send_setpoint(planner_sequence++, 10000, tool0 + V3(0.05 * (1 - std::cos(6 * t)), 0, 0),
                  V3(0.3 * std::sin(6 * t), 0, 0));
  }
  std::uint16_t planner_sequence = 1;
  void send_obstacle(const proto::ObstacleUpdateWire& w, std::size_t length = proto::kObstacleUpdateBytes,
                     bool corrupt = false) {
    std::uint8_t b[proto::kObstacleUpdateBytes];
    proto::encode_obstacle_update(w, b);
    perception.protect(b, sizeof b);
    if (corrupt) b[10] ^= 0x10;
    cell_port.send(ntoa::hal::make_frame(proto::kObstacleUpdateId, b, length, true));
  }

  // One cycle: SYNC, the drives' states, the loop's step on the bus's inputs, the drives move.
  void step() {
    loop.begin_cycle();
    for (int j = 1; j <= 7; ++j) {
      std::uint8_t p[proto::kJointStateBytes];
      proto::encode_joint_state({std::llround(std::ldexp(theta(j - 1), proto::kPositionFractionBits)), 0}, p);
      states[static_cast<std::size_t>(j - 1)].protect(p, sizeof p, static_cast<std::uint8_t>(loop.cycles() & 0x0Fu));
      cell_port.send(ntoa::hal::make_frame(static_cast<std::uint32_t>(0x180 + j), p, sizeof p, true));
    }
    loop.finish_cycle(cell, kH);
    ntoa::hal::CanFrame f;
    while (cell_port.receive(f) == ntoa::hal::CanStatus::ok) {
    }
    const auto& qd = loop.last_command();
    const auto& limit = ntoa::pa10_model<double>().joint_velocity_max_radps;
    worst_ratio = 0;
    for (int j = 0; j < 7; ++j) worst_ratio = std::max(worst_ratio, std::fabs(qd(j)) / limit(j));
    desired = tool() - loop.last_result().error_m;
    theta += kH * qd;
  }
  V3 desired = V3::Zero();  // r_d of the last step: f(theta) - e at that step's theta

  // With the swinging planner until the loop stops (at most `cycles`): the cycles where the speed was first
  // reduced and where the loop stopped, and the fastest command (|qd_j| / qd_max_j) while reduced.
  struct PolicyRun {
    long reduced_at = -1, stopped_at = -1;
    double fastest_reduced = 0;
  };
  PolicyRun until_stopped(int cycles) {
    PolicyRun p;
    for (int k = 0; k < cycles && p.stopped_at < 0; ++k) {
      swing_planner();
      step();
      const auto cycle = static_cast<long>(loop.cycles() - 1);
      const bool reduced = loop.cell_verdict() == CellVerdict::reduced_speed;
      if (p.reduced_at < 0 && reduced) p.reduced_at = cycle;
      if (reduced) p.fastest_reduced = std::max(p.fastest_reduced, worst_ratio);
      if (loop.state() == LoopState::safe_stop) p.stopped_at = cycle;
    }
    return p;
  }
};

// The planner's path: rest to rest over 2 s, p0 + d (1 - cos(pi t / T)) / 2.
struct RestToRest {
  V3 p0, d;
  double T = 2.0;
  V3 at(double t) const { return p0 + d * (t >= T ? 1.0 : (1 - std::cos(M_PI * t / T)) / 2); }
  V3 velocity(double t) const { return t >= T ? V3::Zero() : V3(d * (M_PI / (2 * T) * std::sin(M_PI * t / T))); }
};

}  // namespace

TEST_GROUP(CellInputs){};

// 100 Hz setpoints sent 10 ms ahead: the loop's r_d is the planner's path at the control rate, within the
// Hermite interpolation bound (h^4 / 384 max |p^(4)| = 1e-8 / 384 |d| (pi / T)^4 / 2: 1.1e-11 m), the wire's
// rounding (half of 2^-28 m per coordinate) and 2e-10 m for f(theta) from the wire's 2^-32 rad positions.
TEST(CellInputs, SetpointsFromTheBusAreInterpolatedToTheControlRate) {
  CellRig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  const RestToRest path{r.tool0, V3(0.05, 0.05, 0)};
  const std::uint64_t t0 = 10000;  // the path's t = 0: the reference's anchor when the first setpoint comes
  std::uint16_t sequence = 1;
  double worst_reference = 0, worst_error = 0;
  for (int k = 0; k < 2600; ++k) {
    const std::uint64_t now = r.now_us();
    // Every 10 ms the knot 10 ms ahead.
    if (now % 10000 == 0) {
      const double t = static_cast<double>(now + 10000 - t0) * 1e-6;
      r.send_setpoint(sequence++, 10000, path.at(t), path.velocity(t));
    }
    r.step();
    CHECK_TRUE(r.loop.state() == LoopState::operational);
    if (now >= t0) {
      const double t = static_cast<double>(now - t0) * 1e-6;
      worst_reference = std::max(worst_reference, (r.desired - path.at(t)).norm());
      worst_error = std::max(worst_error, r.loop.last_result().error_m.norm());
    }
  }
  std::printf("\n  100 Hz setpoints: max |r_d - path| = %.2e m, max |e| = %.2e m, %u accepted", worst_reference,
              worst_error, r.cell.setpoints_accepted());
  CHECK(worst_reference <= 1.1e-11 + std::sqrt(3.0) * std::ldexp(1.0, -29) + 2e-10);
  CHECK(worst_error <= 1e-3);
  LONGS_EQUAL(260, r.cell.setpoints_accepted());
}

// A planner that falls silent: the reference runs to the newest knot, then brakes to rest at the
// acceleration limit (holding), and the loop latches SAFE_STOP (setpoint_stale) in the first cycle more
// than setpoint_timeout_us after the newest knot; every command after it is 0.
TEST(CellInputs, APlannerThatFallsSilentHoldsThenStops) {
  CellRig r;
  r.step();
  // x(t) from the first knot's anchor (10 ms): 0.25 t^2 up to 0.2 s (0.5 m/s^2), then 0.1 m/s: moving
  // at 0.1 m/s when the planner stops.
  std::uint16_t sequence = 1;
  std::uint64_t newest = 0;
  for (int k = 0; k < 300; ++k) {
    if (r.now_us() % 10000 == 0) {
      const double t = static_cast<double>(r.now_us()) * 1e-6;
      const V3 p = r.tool0 + V3(t <= 0.2 ? 0.25 * t * t : 0.01 + 0.1 * (t - 0.2), 0, 0);
      r.send_setpoint(sequence++, 10000, p, V3(t <= 0.2 ? 0.5 * t : 0.1, 0, 0));
      newest = r.now_us() + 10000;
    }
    r.step();
  }
  LONGS_EQUAL(sequence - 1, r.cell.setpoints_accepted());
  const std::uint64_t timeout = policy().setpoint_timeout_us;
  long stopped_at = -1;
  V3 at_rest_from = V3::Zero();
  for (int k = 0; k < 800 && stopped_at < 0; ++k) {
    r.step();
    if (r.now_us() - kPeriodUs > newest)
      CHECK_TRUE(r.loop.cell_verdict() == CellVerdict::holding || r.loop.state() != LoopState::operational);
    if (r.now_us() == newest + 100000) at_rest_from = r.tool();  // braking from 0.1 m/s at 5 m/s^2 takes 20 ms
    if (r.loop.state() == LoopState::safe_stop) stopped_at = static_cast<long>(r.loop.cycles() - 1);
  }
  CHECK_TRUE(r.loop.fault() == FaultReason::setpoint_stale);
  // The stopping cycle is the first whose time is more than the timeout past the newest knot.
  LONGS_EQUAL(static_cast<long>((newest + timeout) / kPeriodUs + 1), stopped_at);
  std::printf(
      "\n  planner silent: hold from the newest knot (%.3f s), SAFE_STOP at %.3f s; tool moved %.2e m in its last 0.4 "
      "s",
      static_cast<double>(newest) * 1e-6, static_cast<double>(stopped_at) * 1e-3, (r.tool() - at_rest_from).norm());
  CHECK((r.tool() - at_rest_from).norm() < 1e-4);
  for (int k = 0; k < 5; ++k) {
    r.step();
    CHECK(r.loop.last_command().isZero(0));
  }
}

// Perception at 50 Hz reports a point moving at 0.3 m/s, each update measured 2 ms before the SYNC it
// names: between updates the loop's obstacle is p + v (t - stamp), against the closed form of the true
// motion (the updates carry it exactly, to the wire's rounding). Then perception falls silent: beyond
// obstacle_age_limit_us the speed is reduced (every joint within the fraction of its limit), beyond
// obstacle_timeout_us the loop latches SAFE_STOP (obstacle_stale), each in the first cycle past its age.
TEST(CellInputs, APerceivedObstacleIsPredictedThenItsSilenceReducesSpeedThenStops) {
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

// Every malformed cell frame is refused, counted under its reason, and leaves the obstacle where it was.
TEST(CellInputs, EveryMalformedFrameIsCountedByReasonAndChangesNothing) {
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

// A perception that never reports a slot it owns: the slot ages from the loop's entry into OPERATIONAL
// (cycle 0), so the speed is reduced in the first cycle past 100 ms and the loop stops past 300 ms.
TEST(CellInputs, APerceptionThatNeverReportsStopsTheArm) {
  auto perceived = policy();
  perceived.perceived_slots = 1;
  CellRig r(perceived);
  const auto run = r.until_stopped(400);
  LONGS_EQUAL(101, run.reduced_at);
  LONGS_EQUAL(301, run.stopped_at);
  CHECK_TRUE(r.loop.fault() == FaultReason::obstacle_stale);
  LONGS_EQUAL(0, r.cell.obstacle_updates_accepted());
}

// The wire's 16-bit knot number wraps: 65534, 65535, 0, 1 are newer each, and all taken.
TEST(CellInputs, TheSetpointSequenceWrapsAround) {
  CellRig r;
  r.step();
  for (int k = 0; k < 40; ++k) {
    if (r.now_us() % 10000 == 0)
      r.send_setpoint(static_cast<std::uint16_t>(65534 + k / 10), 10000, r.tool0, V3::Zero());
    r.step();
  }
  LONGS_EQUAL(4, r.cell.setpoints_accepted());
  LONGS_EQUAL(0, r.cell.setpoint_rejected(ntoa::SetpointReject::out_of_sequence));
}

// A policy that cannot judge (here: no setpoint limits) is refused when the loop would use it: FAULT.
TEST(CellInputs, AnInvalidPolicyFaultsTheLoop) {
  auto bad = policy();
  bad.reduced_speed_fraction = -0.5;
  CellRig r(bad);
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::fault);
  CHECK_TRUE(r.loop.fault() == FaultReason::scheme_invalid);
  CHECK(r.loop.last_command().isZero(0));
}

// The pose task's knots: q_d and omega_d taken with the position (the orientation reaches the knot's q at
// its time, turning at its omega), and a knot whose q_d is not of unit length, whose omega_d is faster than
// the policy allows or that turns faster than that from where its segment starts (1 rad in 4 ms) refused
// as out_of_range, the previous knots kept.
TEST(CellInputs, APoseKnotCarriesItsOrientationOrIsRefusedAsOne) {
  using PoseCell = ntoa::app::CellInputs<double, 1, 4, ntoa::kPoseTask>;
  PoseCell cell(policy());
  const V3 p0(0.3, 0.1, 1.0);
  cell.start(p0, ntoa::UnitQuaternion<double>{}, 0);
  proto::E2eLongProtector planner{proto::kTaskSetpointId};
  const double half = 0.01;  // a 0.02 rad turn about z in the 10 ms from the anchor (3 rad/s allow 0.03)
  const auto send = [&](std::uint16_t sequence, std::uint8_t cycle, const std::array<double, 4>& q, const V3& omega) {
    proto::TaskSetpointWire w;
    w.sync_cycle = cycle;
    w.sequence = sequence;
    w.lead_us = 10000;
    put(p0, w.position_q28);
    for (int i = 0; i < 4; ++i)
      w.orientation_q30[i] = static_cast<std::int32_t>(std::llround(std::ldexp(q[static_cast<std::size_t>(i)], 30)));
    put(omega, w.angular_velocity_q28);
    std::uint8_t b[proto::kTaskSetpointBytes];
    proto::encode_task_setpoint(w, b);
    planner.protect(b, sizeof b);
    cell.take(ntoa::hal::make_frame(proto::kTaskSetpointId, b, sizeof b, true), cycle, kPeriodUs, 1);
  };
  send(1, 10, {std::cos(half), 0, 0, std::sin(half)}, V3(0, 0, 0.5));
  send(2, 12, {0.9, 0, 0, 0.1}, V3::Zero());                           // |q| = 0.906: not a rotation
  send(3, 14, {std::cos(half), 0, 0, std::sin(half)}, V3(0, 0, 3.5));  // beyond 3 rad/s
  send(4, 14, {std::cos(0.5), 0, 0, std::sin(0.5)}, V3::Zero());       // 1 rad from the knot 4 ms before
  LONGS_EQUAL(1, cell.setpoints_accepted());
  LONGS_EQUAL(3, cell.rejected(CellReject::out_of_range));
  (void)cell.reference(20000);
  const ntoa::OrientationPoint<double> at_knot = cell.orientation(20000);
  DOUBLES_EQUAL(std::cos(half), at_knot.q.w, 1e-9);
  DOUBLES_EQUAL(std::sin(half), at_knot.q.z, 1e-9);
  DOUBLES_EQUAL(0.5, at_knot.angular_velocity_radps(2), 1e-8);
}

// A policy that names its perceived slots keeps the others as configured fixtures: an update for one is
// refused (unknown_slot) and the obstacle stays where configure() put it.
TEST(CellInputs, AnUpdateForAFixtureSlotIsRefused) {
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
