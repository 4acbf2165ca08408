// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/messages.hpp - the CAN message table of an arm of J joints (CANopen-style COB-IDs: function
// code + node id; drives are nodes 1..J, the controller is node 10) and the codecs of the cyclic,
// E2E-protected messages. Signals are little-endian integers with the resolutions below; docs/protocol.md
// and docs/ntoa.dbc (the 7-joint arm's, written by ntoa-dbc from this table) describe the same layout.
// The names without a joint count (kMessageTable, JointCommandWire, ...) are the 7-joint arm's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/frame_length.hpp"

namespace ntoa::protocol {

constexpr int kJoints = 7;        // the PA10's and the iiwa's: docs/ntoa.dbc and the unsuffixed names
constexpr int kMaxBusJoints = 9;  // drives take the node ids below the controller's
constexpr std::uint8_t kControllerNode = 10;
constexpr std::uint16_t kCycleRateHz = 1000;  // the table's rates are those of a 1 ms cycle
// The publishing periods, in control cycles, the table budgets (ControlLoop refuses faster ones).
constexpr int kControllerStateEveryCycles = 10;
constexpr int kHeartbeatEveryCycles = 100;
constexpr int kNmtStartEveryCycles = 100;

enum class FrameFormat : std::uint8_t { classical, fd };
// The E2E profile that protects a message: none, CRC-8 (e2e.hpp, up to 8 bytes) or CRC-16 (e2e_long.hpp).
enum class E2eProfile : std::uint8_t { none, crc8, crc16 };

struct MessageSpec {
  const char* name = "";
  std::uint16_t can_id = 0;  // the first id; `count` consecutive nodes use can_id + 0 .. count - 1
  std::uint8_t count = 0;    // how many such frames (one per drive for per-drive messages)
  std::uint8_t payload_bytes = 0;
  FrameFormat format = FrameFormat::classical;
  E2eProfile e2e = E2eProfile::none;
  std::uint16_t max_per_second = 0;  // worst-case rate of each frame at a 1 ms cycle (events at their maximum)
  bool controller_too = false;       // one per drive and, last, the controller's own (node 10)
  std::uint8_t every_cycles = 0;     // sent once every so many control cycles (0: events, at max_per_second)
};

// COB-IDs: 0x080 SYNC, 0x080 + node EMCY, 0x180 + node TPDO (state), 0x200 + node RPDO (commands),
// 0x700 + node heartbeat, 0x000 NMT. Deviation from CANopen: the J velocity commands travel in ONE
// CAN FD frame from the controller (0x20A) that every drive receives, instead of J RPDOs.
constexpr std::uint16_t kSyncId = 0x080;
constexpr std::uint16_t kEmergencyBase = 0x080;
constexpr std::uint16_t kJointStateBase = 0x180;  // + joint number 1..J
constexpr std::uint16_t kControllerStateId = 0x180 + kControllerNode;
constexpr std::uint16_t kJointCommandId = 0x200 + kControllerNode;
constexpr std::uint16_t kHeartbeatBase = 0x700;
constexpr std::uint16_t kNmtId = 0x000;

constexpr std::size_t kSyncBytes = 3;
constexpr std::size_t kJointStateBytes = 8;
constexpr std::size_t kControllerStateBytes = 8;

// JOINT_COMMAND's payload (4 header bytes, CRC-16 profile: e2e_long.hpp, and an int32 per joint) and the
// CAN FD frame that holds it (zero padding up to the next legal length).
constexpr std::size_t kJointCommandHeaderBytes = 4;
constexpr std::size_t joint_command_bytes(int joints) {
  return kJointCommandHeaderBytes + 4 * static_cast<std::size_t>(joints);
}
constexpr std::size_t joint_command_frame_bytes(int joints) {
  return static_cast<std::size_t>(fd_frame_bytes(static_cast<int>(joint_command_bytes(joints))));
}
constexpr std::size_t kJointCommandBytes = joint_command_bytes(kJoints);             // 32 bytes of payload ...
constexpr std::size_t kJointCommandFrameBytes = joint_command_frame_bytes(kJoints);  // ... in a 32-byte frame

// The cell's inputs (cell_messages.hpp has their codecs): a planner's TASK_SETPOINT and a perception
// system's OBSTACLE_UPDATE, to the controller (RPDO 2 and 3 of node 10), CRC-16 profile. They are not
// locked to the control cycle: the table budgets them at their worst rates (docs/protocol.md).
constexpr std::uint16_t kTaskSetpointId = 0x300 + kControllerNode;
constexpr std::uint16_t kObstacleUpdateId = 0x400 + kControllerNode;
constexpr std::size_t kTaskSetpointBytes = 64;  // the pose task's layout; the position task ignores q_d, omega_d
constexpr std::size_t kObstacleUpdateBytes = 48;
constexpr std::uint16_t kSetpointMaxPerSecond =
    100;  // the planner's budget (the interpolator takes up to the control rate)
constexpr std::uint16_t kObstacleUpdatesMaxPerSecond = 100;  // the perception's, all obstacles together

template <int Joints>
constexpr std::array<MessageSpec, 9> message_table() {
  static_assert(Joints >= 1 && Joints <= kMaxBusJoints, "drives are nodes 1 .. 9");
  constexpr auto count = static_cast<std::uint8_t>(Joints);
  constexpr auto nodes = static_cast<std::uint8_t>(Joints + 1);
  constexpr auto command = static_cast<std::uint8_t>(joint_command_bytes(Joints));
  return {{
      {"SYNC", kSyncId, 1, kSyncBytes, FrameFormat::fd, E2eProfile::crc8, kCycleRateHz, false, 1},
      {"JOINT_STATE", kJointStateBase + 1, count, kJointStateBytes, FrameFormat::fd, E2eProfile::crc8, kCycleRateHz,
       false, 1},
      {"JOINT_COMMAND", kJointCommandId, 1, command, FrameFormat::fd, E2eProfile::crc16, kCycleRateHz, false, 1},
      {"CONTROLLER_STATE", kControllerStateId, 1, kControllerStateBytes, FrameFormat::fd, E2eProfile::crc8,
       kCycleRateHz / kControllerStateEveryCycles, false, kControllerStateEveryCycles},
      {"EMCY", kEmergencyBase + 1, nodes, 8, FrameFormat::fd, E2eProfile::none, 10,
       true},  // events: inhibit time 100 ms each
      {"HEARTBEAT", kHeartbeatBase + 1, nodes, 1, FrameFormat::classical, E2eProfile::none,
       kCycleRateHz / kHeartbeatEveryCycles, true, kHeartbeatEveryCycles},
      {"NMT", kNmtId, 1, 2, FrameFormat::classical, E2eProfile::none, kCycleRateHz / kNmtStartEveryCycles, false,
       kNmtStartEveryCycles},
      {"TASK_SETPOINT", kTaskSetpointId, 1, kTaskSetpointBytes, FrameFormat::fd, E2eProfile::crc16,
       kSetpointMaxPerSecond, false, 0},
      {"OBSTACLE_UPDATE", kObstacleUpdateId, 1, kObstacleUpdateBytes, FrameFormat::fd, E2eProfile::crc16,
       kObstacleUpdatesMaxPerSecond, false, 0},
  }};
}

template <int Joints>
inline constexpr std::array<MessageSpec, 9> kMessageTableOf = message_table<Joints>();
inline constexpr const std::array<MessageSpec, 9>& kMessageTable = kMessageTableOf<kJoints>;

// The id of the n-th frame of a message (n < count): drives 1..J at can_id + n; for per-node messages
// that the controller (node 10) sends too, its own is the last.
constexpr std::uint16_t instance_id(const MessageSpec& m, int n) {
  const bool controller_instance = m.controller_too && n == m.count - 1;
  return static_cast<std::uint16_t>(controller_instance ? m.can_id - 1 + kControllerNode : m.can_id + n);
}

// The message of the J-joint table a frame id belongs to, or nullptr.
template <int Joints = kJoints>
constexpr const MessageSpec* message_of(std::uint32_t id) {
  for (const MessageSpec& m : kMessageTableOf<Joints>) {
    for (int n = 0; n < m.count; ++n) {
      if (instance_id(m, n) == id) return &m;
    }
  }
  return nullptr;
}

// Resolutions of the wire integers. Positions travel as binary fractions of a radian with 32 fraction bits,
// the controller's Q31.32 format: a fixed-point controller receives them bit-exact, and the bus adds
// 1.2e-10 rad of rounding at most (under 2e-10 m at the tool), so it is transparent to the closed loop.
constexpr int kPositionFractionBits = 32;  // int36: +-8 rad, 2.3e-10 rad
constexpr int kPositionBits = 36;
constexpr int kCommandFractionBits = 28;                 // int32: +-8 rad/s, 3.7e-9 rad/s
constexpr double kStateVelocityResolution_radps = 1e-3;  // int16: +-32.767 rad/s

namespace detail {
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFFu);
}
inline std::int32_t get_i32(const std::uint8_t* p) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return static_cast<std::int32_t>(u);
}
inline std::int16_t get_i16(const std::uint8_t* p) { return static_cast<std::int16_t>(get_u16(p)); }
}  // namespace detail

// JOINT_STATE (0x181 .. 0x180 + J), 8 bytes, little-endian bit numbering as in the DBC:
// bits 0-7 CRC, 8-11 alive counter, 12-47 position int36 (2^-32 rad), 48-63 velocity int16 (1 mrad/s).
// The drive's NMT state is in its heartbeat; a drive sends states only while operational.
struct JointStateWire {
  std::int64_t position_q32;  // within +-2^35
  std::int16_t velocity_mradps;
};

constexpr std::int64_t kPositionRawMax = (std::int64_t{1} << (kPositionBits - 1)) - 1;

// Positions beyond +-(2^35 - 1) are clamped, never wrapped to the other sign.
inline void encode_joint_state(const JointStateWire& s, std::uint8_t (&out)[kJointStateBytes]) {
  const std::int64_t clamped = s.position_q32 > kPositionRawMax
                                   ? kPositionRawMax
                                   : (s.position_q32 < -kPositionRawMax ? -kPositionRawMax : s.position_q32);
  const std::uint64_t pos = static_cast<std::uint64_t>(clamped) & ((std::uint64_t{1} << kPositionBits) - 1);
  out[0] = 0;
  out[1] = static_cast<std::uint8_t>((pos & 0x0Fu) << 4);
  for (int i = 0; i < 4; ++i) out[2 + i] = static_cast<std::uint8_t>((pos >> (4 + 8 * i)) & 0xFFu);
  detail::put_u16(out + 6, static_cast<std::uint16_t>(s.velocity_mradps));
}

inline JointStateWire decode_joint_state(const std::uint8_t (&in)[kJointStateBytes]) {
  std::uint64_t pos = static_cast<std::uint64_t>(in[1] >> 4);
  for (int i = 0; i < 4; ++i) pos |= static_cast<std::uint64_t>(in[2 + i]) << (4 + 8 * i);
  const std::uint64_t sign = std::uint64_t{1} << (kPositionBits - 1);
  const auto position = static_cast<std::int64_t>(pos ^ sign) - static_cast<std::int64_t>(sign);  // sign-extend
  return {position, detail::get_i16(in + 6)};
}

// JOINT_COMMAND (0x20A), 4 + 4 J bytes (32 for 7 joints): [0..1] CRC-16, [2] counter (the SYNC cycle it
// answers), [3] controller state, [4 + 4 j .. 7 + 4 j] velocity of joint j + 1, int32 (2^-28 rad/s).
template <int Joints>
struct JointCommandWireOf {
  std::int32_t velocity_q28[Joints];
  std::uint8_t controller_state;
};
using JointCommandWire = JointCommandWireOf<kJoints>;

template <int Joints>
void encode_joint_command(const JointCommandWireOf<Joints>& c, std::uint8_t (&out)[joint_command_bytes(Joints)]) {
  out[0] = out[1] = out[2] = 0;
  out[3] = c.controller_state;
  for (int j = 0; j < Joints; ++j)
    detail::put_i32(out + kJointCommandHeaderBytes + 4 * static_cast<std::ptrdiff_t>(j), c.velocity_q28[j]);
}

// What one drive reads of a JOINT_COMMAND payload: its own joint's velocity (joint 0-based) and the state.
inline std::int32_t joint_command_velocity_q28(const std::uint8_t* payload, int joint) {
  return detail::get_i32(payload + kJointCommandHeaderBytes + 4 * static_cast<std::ptrdiff_t>(joint));
}
inline std::uint8_t joint_command_controller_state(const std::uint8_t* payload) { return payload[3]; }
inline std::uint8_t joint_command_counter(const std::uint8_t* payload) { return payload[2]; }

template <int Joints = kJoints>
JointCommandWireOf<Joints> decode_joint_command(const std::uint8_t (&in)[joint_command_bytes(Joints)]) {
  JointCommandWireOf<Joints> c{};
  for (int j = 0; j < Joints; ++j) c.velocity_q28[j] = joint_command_velocity_q28(in, j);
  c.controller_state = joint_command_controller_state(in);
  return c;
}

// CONTROLLER_STATE (0x18A), 8 bytes, 100 Hz and on every state change: [0] CRC, [1] counter | state << 4,
// [2] fault reason, [3] last step status, [4..5] rejected frames (u16, saturating), [6..7] overruns (u16).
struct ControllerStateWire {
  std::uint8_t state, fault, step_status;
  std::uint16_t rejected_frames, overruns;
};

inline void encode_controller_state(const ControllerStateWire& c, std::uint8_t (&out)[kControllerStateBytes]) {
  out[0] = 0;
  out[1] = static_cast<std::uint8_t>((c.state & 0x0Fu) << 4);
  out[2] = c.fault;
  out[3] = c.step_status;
  detail::put_u16(out + 4, c.rejected_frames);
  detail::put_u16(out + 6, c.overruns);
}

inline ControllerStateWire decode_controller_state(const std::uint8_t (&in)[kControllerStateBytes]) {
  return {static_cast<std::uint8_t>(in[1] >> 4), in[2], in[3], detail::get_u16(in + 4), detail::get_u16(in + 6)};
}

// NMT (0x000), 2 bytes: [0] command specifier, [1] node id (0 = all nodes). CANopen values.
enum class NmtCommand : std::uint8_t { start = 0x01, stop = 0x02, enter_pre_operational = 0x80, reset_node = 0x81 };
// HEARTBEAT (0x700 + node), 1 byte: the node's NMT state. CANopen values.
enum class NmtState : std::uint8_t { boot_up = 0x00, stopped = 0x04, operational = 0x05, pre_operational = 0x7F };
constexpr std::size_t kNmtBytes = 2;
constexpr std::size_t kHeartbeatBytes = 1;

// EMCY (0x080 + node), 8 bytes: [0..1] CANopen error code, [2] error register, [3] ntoa reason code,
// [4] joint (1..J, 0 = none), [5..7] zero. Sent once when a fault latches.
constexpr std::size_t kEmergencyBytes = 8;
constexpr std::uint16_t kEmcyCommunication = 0x8100;  // generic communication error
constexpr std::uint16_t kEmcyHeartbeat = 0x8130;      // life guard / heartbeat error (a silent drive)
constexpr std::uint16_t kEmcyBusOffRecovered = 0x8140;
constexpr std::uint16_t kEmcySoftware = 0x6100;  // internal software (scheme refused, overrun)

inline void encode_emergency(std::uint16_t code, std::uint8_t reason, std::uint8_t joint,
                             std::uint8_t (&out)[kEmergencyBytes]) {
  detail::put_u16(out, code);
  out[2] = static_cast<std::uint8_t>((code >> 12) == 0x8 ? 0x11 : 0x01);  // generic (+ communication) bit
  out[3] = reason;
  out[4] = joint;
  out[5] = out[6] = out[7] = 0;
}

// SYNC (0x080), 3 bytes: [0] CRC, [1] counter, [2] cycle counter (wraps at 256).
inline void encode_sync(std::uint8_t cycle, std::uint8_t (&out)[kSyncBytes]) {
  out[0] = 0;
  out[1] = 0;
  out[2] = cycle;
}

}  // namespace ntoa::protocol
