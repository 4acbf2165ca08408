// ntoa/protocol/messages.hpp - the CAN message table of a 7-joint arm (CANopen-style COB-IDs: function
// code + node id; drives are nodes 1..7, the controller is node 10) and the codecs of the cyclic,
// E2E-protected messages. Signals are little-endian integers with the resolutions below; docs/protocol.md
// and docs/ntoa.dbc describe the same layout.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ntoa::protocol {

constexpr int kJoints = 7;
constexpr std::uint8_t kControllerNode = 10;

enum class FrameFormat : std::uint8_t { classical, fd };

struct MessageSpec {
  const char* name;
  std::uint16_t can_id;      // the first id; `count` consecutive nodes use can_id + 0 .. count - 1
  std::uint8_t count;        // how many such frames (one per drive for per-drive messages)
  std::uint8_t payload_bytes;
  FrameFormat format;
  bool e2e;
  std::uint16_t max_per_second;  // worst-case rate of each frame (events budgeted at their maximum)
};

// COB-IDs: 0x080 SYNC, 0x080 + node EMCY, 0x180 + node TPDO (state), 0x200 + node RPDO (commands),
// 0x700 + node heartbeat, 0x000 NMT. Deviation from CANopen: the seven velocity commands travel in ONE
// CAN FD frame from the controller (0x20A) that every drive receives, instead of seven RPDOs.
constexpr std::uint16_t kSyncId = 0x080;
constexpr std::uint16_t kEmergencyBase = 0x080;
constexpr std::uint16_t kJointStateBase = 0x180;  // + joint number 1..7
constexpr std::uint16_t kControllerStateId = 0x180 + kControllerNode;
constexpr std::uint16_t kJointCommandId = 0x200 + kControllerNode;
constexpr std::uint16_t kHeartbeatBase = 0x700;
constexpr std::uint16_t kNmtId = 0x000;

constexpr std::size_t kSyncBytes = 3;
constexpr std::size_t kJointStateBytes = 8;
constexpr std::size_t kJointCommandBytes = 2 + 4 * kJoints;  // 30, sent in a 32-byte CAN FD frame
constexpr std::size_t kControllerStateBytes = 8;

constexpr MessageSpec kMessageTable[] = {
    {"SYNC", kSyncId, 1, kSyncBytes, FrameFormat::fd, true, 1000},
    {"JOINT_STATE", kJointStateBase + 1, kJoints, kJointStateBytes, FrameFormat::fd, true, 1000},
    {"JOINT_COMMAND", kJointCommandId, 1, kJointCommandBytes, FrameFormat::fd, true, 1000},
    {"CONTROLLER_STATE", kControllerStateId, 1, kControllerStateBytes, FrameFormat::fd, true, 100},
    {"EMCY", kEmergencyBase + 1, kJoints + 1, 8, FrameFormat::fd, false, 10},  // inhibit time 100 ms each
    {"HEARTBEAT", kHeartbeatBase + 1, kJoints + 1, 1, FrameFormat::classical, false, 10},
    {"NMT", kNmtId, 1, 2, FrameFormat::classical, false, 10},
};

// Resolutions of the wire integers.
constexpr double kPositionResolution_rad = 1e-6;      // int32: +-2147 rad
constexpr double kStateVelocityResolution_radps = 1e-3;  // int16: +-32.767 rad/s
constexpr double kCommandResolution_radps = 1e-6;     // int32: +-2147 rad/s

namespace detail {
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFFu);
}
inline std::int32_t get_i32(const std::uint8_t* p) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return static_cast<std::int32_t>(u);
}
inline std::int16_t get_i16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}
}  // namespace detail

// JOINT_STATE (0x181 .. 0x187), 8 bytes: [0] CRC, [1] counter | drive status << 4,
// [2..5] position int32 (1 urad), [6..7] velocity int16 (1 mrad/s).
struct JointStateWire {
  std::int32_t position_urad;
  std::int16_t velocity_mradps;
  std::uint8_t drive_status;  // 4 bits: NMT-like state of the drive
};

inline void encode_joint_state(const JointStateWire& s, std::uint8_t (&out)[kJointStateBytes]) {
  out[0] = 0;
  out[1] = static_cast<std::uint8_t>((s.drive_status & 0x0Fu) << 4);
  detail::put_i32(out + 2, s.position_urad);
  detail::put_u16(out + 6, static_cast<std::uint16_t>(s.velocity_mradps));
}

inline JointStateWire decode_joint_state(const std::uint8_t (&in)[kJointStateBytes]) {
  return {detail::get_i32(in + 2), detail::get_i16(in + 6), static_cast<std::uint8_t>(in[1] >> 4)};
}

// JOINT_COMMAND (0x20A), 30 bytes: [0] CRC, [1] counter | controller state << 4,
// [2 + 4 j .. 5 + 4 j] velocity of joint j + 1, int32 (1 urad/s).
struct JointCommandWire {
  std::int32_t velocity_uradps[kJoints];
  std::uint8_t controller_state;
};

inline void encode_joint_command(const JointCommandWire& c, std::uint8_t (&out)[kJointCommandBytes]) {
  out[0] = 0;
  out[1] = static_cast<std::uint8_t>((c.controller_state & 0x0Fu) << 4);
  for (int j = 0; j < kJoints; ++j) detail::put_i32(out + 2 + 4 * j, c.velocity_uradps[j]);
}

inline JointCommandWire decode_joint_command(const std::uint8_t (&in)[kJointCommandBytes]) {
  JointCommandWire c{};
  for (int j = 0; j < kJoints; ++j) c.velocity_uradps[j] = detail::get_i32(in + 2 + 4 * j);
  c.controller_state = static_cast<std::uint8_t>(in[1] >> 4);
  return c;
}

// SYNC (0x080), 3 bytes: [0] CRC, [1] counter, [2] cycle counter (wraps at 256).
inline void encode_sync(std::uint8_t cycle, std::uint8_t (&out)[kSyncBytes]) {
  out[0] = 0;
  out[1] = 0;
  out[2] = cycle;
}

}  // namespace ntoa::protocol
