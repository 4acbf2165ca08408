// SPDX-License-Identifier: Apache-2.0
// cell_rig.hpp - what the tests of the cell's inputs from the bus share (cell_*_test.cpp, one translation unit
// per behaviour): the PA10's loop on a loopback bus with ideal drives (theta += h qd), a planner sending
// TASK_SETPOINT and a perception node sending OBSTACLE_UPDATE, the default staleness policy, and a run with a
// swinging planner until the loop stops.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "fake_clock.hpp"
#include "joint_state_ids.hpp"
#include "pa10_loops.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

namespace ntoa::test::cell_rig {

using Loop = ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1>;
using Cell = Loop::Cell;
using ntoa::app::CellReject;
using ntoa::app::CellVerdict;
using ntoa::app::FaultReason;
using ntoa::app::LoopState;
using V3 = ntoa::Vector3<double>;
namespace proto = ntoa::protocol;

inline constexpr std::uint32_t kPeriodUs = 1000;
inline constexpr double kH = 1e-3;

inline void put(const V3& v, std::int32_t (&out)[3]) {
  for (int i = 0; i < 3; ++i) out[i] = ntoa::protocol::cell_wire_q28(v(i));
}

inline ntoa::app::CellPolicy<double> policy() {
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

}  // namespace ntoa::test::cell_rig
