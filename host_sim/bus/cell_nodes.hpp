// SPDX-License-Identifier: Apache-2.0
// cell_nodes.hpp (simulator internals) - the planner and the perception of a robot cell as bus nodes
//: the planner sends TASK_SETPOINT frames at the scenario's setpoint_rate_hz, each a knot of the
// desired path kPlannerLeadPeriods planner periods ahead; the perception sends an OBSTACLE_UPDATE per obstacle at
// obstacle_rate_hz, where the obstacle truly is (the scenario's motion) and how fast it moves, measured at
// the SYNC it names. Either falls silent from its --silence time. Both share one port (one node).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ntoa/app/cell_inputs.hpp"
#include "ntoa/cell/cell_input_policy.hpp"
#include "ntoa/cell/cell_reference.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/scenario.hpp"

namespace ntoa::sim {

// How many planner periods ahead each knot lies. With one, a single lost knot leaves the reference past its
// newest knot (holding: braking to rest) and every later knot, one period ahead of a path the braked
// reference can no longer reach within the acceleration limit, is refused as too_abrupt until the
// setpoints go stale; with three, a lost knot (or two) only lengthens a segment between the knots ahead.
// The frame's lead is 16 bits: a planner period longer than 20 ms (a rate that does not divide the loop's,
// rounded) leads by 65 ms at most, still more than two periods.
constexpr long kPlannerLeadPeriods = 3;
constexpr long kMaxLeadUs = 65000;

class CellNodes {
 public:
  CellNodes(const Scenario& sc, const FaultSpec& faults, double control_rate_hz, hal::CanPort& port)
      : sc_(sc),
        faults_(faults),
        reference_(sc),
        port_(port),
        period_us_(cell::loop_period_us(control_rate_hz)),
        planner_every_(sc.setpoint_rate_hz > 0 ? every(control_rate_hz, sc.setpoint_rate_hz) : 0),
        perception_every_(sc.obstacle_rate_hz > 0 ? every(control_rate_hz, sc.obstacle_rate_hz) : 0) {}

  bool planner() const { return planner_every_ > 0; }
  bool perception() const { return perception_every_ > 0; }
  long setpoints_sent() const { return setpoints_sent_; }
  long obstacle_updates_sent() const { return updates_sent_; }

  // After the SYNC of cycle `cycle` (the controller's count, whose low byte the SYNC carries), at trajectory
  // time t; the planner only once the loop is operational.
  void send(long cycle, double t, bool operational) {
    drain();
    const auto sync = static_cast<std::uint8_t>(cycle & 0xFF);
    if (planner() && operational && cycle % planner_every_ == 0 && !silent(faults_.planner_silent_from_s, t))
      send_setpoint(sync, t);
    if (perception() && cycle % perception_every_ == 0 && !silent(faults_.perception_silent_from_s, t)) {
      for (std::size_t k = 0; k < sc_.obstacles.size(); ++k) {
        if (sc_.is_perceived(k)) send_obstacle(sync, k, t);
      }
    }
  }

 private:
  // The cell's nodes take no frames: they read their queue empty, as a CAN controller's acceptance filter drops
  // what it does not take, so that the bus's overflows count frames a listening node lost, not these.
  void drain() {
    hal::CanFrame f;
    while (port_.receive(f) == hal::CanStatus::ok) {
    }
  }
  static long every(double rate_hz, double node_rate_hz) { return std::max(1L, std::lround(rate_hz / node_rate_hz)); }
  static bool silent(double from_s, double t) { return from_s >= 0 && t >= from_s; }
  static void put(const Vector3<double>& v, std::int32_t (&out)[3]) {
    for (int i = 0; i < 3; ++i) out[i] = ntoa::protocol::cell_wire_q28(v(i));
  }

  void send_setpoint(std::uint8_t sync, double t) {
    const auto lead_us =
        static_cast<std::uint16_t>(std::min<long>(kPlannerLeadPeriods * planner_every_ * period_us_, kMaxLeadUs));
    const auto knot = reference_.at<double, kPoseTask>(t + lead_us * 1e-6);  // a position task ignores q_d, omega_d
    protocol::TaskSetpointWire w;
    w.sync_cycle = sync;
    w.sequence = sequence_++;
    w.lead_us = lead_us;
    put(knot.position_m, w.position_q28);
    put(knot.velocity_mps, w.velocity_q28);
    const UnitQuaternion<double>& q = knot.orientation.desired;
    const double components[4] = {q.w, q.x, q.y, q.z};
    for (int i = 0; i < 4; ++i)
      w.orientation_q30[i] =
          static_cast<std::int32_t>(std::llround(std::ldexp(components[i], protocol::kQuaternionFractionBits)));
    put(knot.orientation.angular_velocity_radps, w.angular_velocity_q28);
    std::uint8_t b[protocol::kTaskSetpointBytes];
    protocol::encode_task_setpoint(w, b);
    setpoint_protector_.protect(b, sizeof b);
    if (port_.send(hal::make_frame(protocol::kTaskSetpointId, b, sizeof b, true)) == hal::CanStatus::ok)
      ++setpoints_sent_;
  }

  void send_obstacle(std::uint8_t sync, std::size_t k, double t) {
    const Obstacle<double> o = sc_.obstacle_at(k, t);
    protocol::ObstacleUpdateWire w;
    w.sync_cycle = sync;
    w.slot = static_cast<std::uint8_t>(k);
    w.shape = static_cast<std::uint8_t>(o.kind);
    put(o.edges[0].a_m, w.a_q28);
    put(o.edges[0].b_m, w.b_q28);
    w.radius_q28 = static_cast<std::int32_t>(
        std::ceil(std::ldexp(o.radius_m, protocol::kCellLengthFractionBits)));  // never smaller
    put(o.velocity_mps, w.velocity_q28);
    std::uint8_t b[protocol::kObstacleUpdateBytes];
    protocol::encode_obstacle_update(w, b);
    obstacle_protector_.protect(b, sizeof b);
    if (port_.send(hal::make_frame(protocol::kObstacleUpdateId, b, sizeof b, true)) == hal::CanStatus::ok)
      ++updates_sent_;
  }

  const Scenario& sc_;
  const FaultSpec& faults_;
  cell::CellReference reference_;
  hal::CanPort& port_;
  std::uint32_t period_us_;
  long planner_every_, perception_every_;
  std::uint16_t sequence_ = 1;
  long setpoints_sent_ = 0, updates_sent_ = 0;
  protocol::E2eLongProtector setpoint_protector_{protocol::kTaskSetpointId},
      obstacle_protector_{protocol::kObstacleUpdateId};
};

}  // namespace ntoa::sim
