// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/cell_messages.hpp - the codecs of the cell's inputs to the controller: a
// planner's TASK_SETPOINT (0x30A, a knot r_d, r_d_dot of eq. (6), and for the pose task q_d, omega_d) and a
// perception system's OBSTACLE_UPDATE (0x40A, one obstacle: shape, position(s), radius, velocity). Both are
// CAN FD frames under the CRC-16 profile (e2e_long.hpp: bytes 0..1 CRC, byte 2 counter). Times are given
// against the controller's SYNC: byte 3 is the low byte of a SYNC's cycle counter (the latest the sender
// saw, at most 255 cycles back), so no clock synchronisation is needed. Fields are raw wire integers:
// lengths and metres at 2^-28 (int32: +-8 m, 3.7e-9 m), quaternions at 2^-30. The receiver range-checks
// them (app/cell_inputs.hpp); docs/protocol.md and docs/ntoa.dbc describe the same layout.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/messages.hpp"

namespace ntoa::protocol {

constexpr int kCellLengthFractionBits = 28;  // m, m/s and rad/s
constexpr int kQuaternionFractionBits = 30;

// A length, speed or rate as its wire integer (nearest), for the senders: a planner, a perception, a test
// harness. The firmware only decodes.
inline std::int32_t cell_wire_q28(double v) {
  return static_cast<std::int32_t>(std::llround(std::ldexp(v, kCellLengthFractionBits)));
}

// TASK_SETPOINT, 64 bytes: [3] SYNC cycle, [4..5] sequence (u16, the planner's knot number), [6..7] lead
// (u16 us: the knot's time after that SYNC), [8..19] r_d (3 x int32), [20..31] r_d_dot, [32..47] q_d (w, x,
// y, z), [48..59] omega_d, [60..63] zero. A position task ignores q_d and omega_d.
struct TaskSetpointWire {
  std::uint8_t sync_cycle = 0;
  std::uint16_t sequence = 0;
  std::uint16_t lead_us = 0;
  std::int32_t position_q28[3] = {};
  std::int32_t velocity_q28[3] = {};
  std::int32_t orientation_q30[4] = {};
  std::int32_t angular_velocity_q28[3] = {};
};

// OBSTACLE_UPDATE, 48 bytes: [3] SYNC cycle, [4] slot (the obstacle's index in the controller's set),
// [5] shape (ObstacleKind: 0 point, 1 segment, 3 sphere, 4 capsule), [6..7] when it was measured (int16 us
// after that SYNC, negative before), [8..19] a, [20..31] b (the segment's and capsule's other end; a again
// for the others), [32..35] radius (int32, 2^-28 m), [36..47] velocity (3 x int32, 2^-28 m/s).
struct ObstacleUpdateWire {
  std::uint8_t sync_cycle = 0, slot = 0, shape = 0;
  std::int16_t offset_us = 0;
  std::int32_t a_q28[3] = {};
  std::int32_t b_q28[3] = {};
  std::int32_t radius_q28 = 0;
  std::int32_t velocity_q28[3] = {};
};

namespace detail {
inline void put_i32s(std::uint8_t* p, const std::int32_t* v, int n) {
  for (int i = 0; i < n; ++i) put_i32(p + 4 * static_cast<std::ptrdiff_t>(i), v[i]);
}
inline void get_i32s(const std::uint8_t* p, std::int32_t* v, int n) {
  for (int i = 0; i < n; ++i) v[i] = get_i32(p + 4 * static_cast<std::ptrdiff_t>(i));
}
}  // namespace detail

// The header's CRC and counter are left zero for the protector (E2eLongProtector).
inline void encode_task_setpoint(const TaskSetpointWire& s, std::uint8_t (&out)[kTaskSetpointBytes]) {
  for (std::uint8_t& b : out) b = 0;
  out[3] = s.sync_cycle;
  detail::put_u16(out + 4, s.sequence);
  detail::put_u16(out + 6, s.lead_us);
  detail::put_i32s(out + 8, s.position_q28, 3);
  detail::put_i32s(out + 20, s.velocity_q28, 3);
  detail::put_i32s(out + 32, s.orientation_q30, 4);
  detail::put_i32s(out + 48, s.angular_velocity_q28, 3);
}

inline TaskSetpointWire decode_task_setpoint(const std::uint8_t* in) {
  TaskSetpointWire s;
  s.sync_cycle = in[3];
  s.sequence = detail::get_u16(in + 4);
  s.lead_us = detail::get_u16(in + 6);
  detail::get_i32s(in + 8, s.position_q28, 3);
  detail::get_i32s(in + 20, s.velocity_q28, 3);
  detail::get_i32s(in + 32, s.orientation_q30, 4);
  detail::get_i32s(in + 48, s.angular_velocity_q28, 3);
  return s;
}

inline void encode_obstacle_update(const ObstacleUpdateWire& u, std::uint8_t (&out)[kObstacleUpdateBytes]) {
  out[0] = out[1] = out[2] = 0;
  out[3] = u.sync_cycle;
  out[4] = u.slot;
  out[5] = u.shape;
  detail::put_u16(out + 6, static_cast<std::uint16_t>(u.offset_us));
  detail::put_i32s(out + 8, u.a_q28, 3);
  detail::put_i32s(out + 20, u.b_q28, 3);
  detail::put_i32(out + 32, u.radius_q28);
  detail::put_i32s(out + 36, u.velocity_q28, 3);
}

inline ObstacleUpdateWire decode_obstacle_update(const std::uint8_t* in) {
  ObstacleUpdateWire u;
  u.sync_cycle = in[3];
  u.slot = in[4];
  u.shape = in[5];
  u.offset_us = detail::get_i16(in + 6);
  detail::get_i32s(in + 8, u.a_q28, 3);
  detail::get_i32s(in + 20, u.b_q28, 3);
  u.radius_q28 = detail::get_i32(in + 32);
  detail::get_i32s(in + 36, u.velocity_q28, 3);
  return u;
}

}  // namespace ntoa::protocol
