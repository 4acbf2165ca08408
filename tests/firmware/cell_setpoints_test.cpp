// SPDX-License-Identifier: Apache-2.0
// The control loop's path from the planner's TASK_SETPOINT frames (app/cell_inputs.hpp): 100 Hz setpoints
// interpolated to the control rate (against the closed form of the planner's path), a silent planner that brings
// the tool to rest and the loop to SAFE_STOP at the documented time, the knot number's wrap, and a pose task's
// knots with their orientation.
#include <cmath>
#include <cstdio>

#include "cell_rig.hpp"

using namespace ntoa::test::cell_rig;

namespace {

// The planner's path: rest to rest over 2 s, p0 + d (1 - cos(pi t / T)) / 2.
struct RestToRest {
  V3 p0, d;
  double T = 2.0;
  V3 at(double t) const { return p0 + d * (t >= T ? 1.0 : (1 - std::cos(M_PI * t / T)) / 2); }
  V3 velocity(double t) const { return t >= T ? V3::Zero() : V3(d * (M_PI / (2 * T) * std::sin(M_PI * t / T))); }
};

}  // namespace

TEST_GROUP(CellSetpoints){};

// 100 Hz setpoints sent 10 ms ahead: the loop's r_d is the planner's path at the control rate, within the
// Hermite interpolation bound (h^4 / 384 max |p^(4)| = 1e-8 / 384 |d| (pi / T)^4 / 2: 1.1e-11 m), the wire's
// rounding (half of 2^-28 m per coordinate) and 2e-10 m for f(theta) from the wire's 2^-32 rad positions.
TEST(CellSetpoints, SetpointsFromTheBusAreInterpolatedToTheControlRate) {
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
TEST(CellSetpoints, APlannerThatFallsSilentHoldsThenStops) {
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

// The wire's 16-bit knot number wraps: 65534, 65535, 0, 1 are newer each, and all taken.
TEST(CellSetpoints, TheSetpointSequenceWrapsAround) {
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

// The pose task's knots: q_d and omega_d taken with the position (the orientation reaches the knot's q at
// its time, turning at its omega), and a knot whose q_d is not of unit length, whose omega_d is faster than
// the policy allows or that turns faster than that from where its segment starts (1 rad in 4 ms) refused
// as out_of_range, the previous knots kept.
TEST(CellSetpoints, APoseKnotCarriesItsOrientationOrIsRefusedAsOne) {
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
