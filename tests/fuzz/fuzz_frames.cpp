// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the CAN frame decoders and the E2E checker on arbitrary bytes. The input is a sequence of
// frames [id low, id high, length, payload...]; every frame goes through every decoder whose length it
// has and through a persistent E2E checker per data id (as a receiver sees a stream). Properties: a
// decode followed by an encode reproduces the payload bits the format defines; the checker accepts a
// frame only when its CRC is the one the protector writes; an accepted frame repeated (with no resync between) is never accepted.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include <type_traits>

#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"

namespace {

using namespace ntoa::protocol;

void check_joint_state(const std::uint8_t* p, std::size_t n) {
  if (n != kJointStateBytes) return;
  std::uint8_t in[kJointStateBytes];
  std::memcpy(in, p, n);
  const JointStateWire w = decode_joint_state(in);
  NTOA_FUZZ_CHECK(w.position_q32 >= -(kPositionRawMax + 1) && w.position_q32 <= kPositionRawMax);
  std::uint8_t out[kJointStateBytes];
  encode_joint_state(w, out);
  // Bits 12-63 are the data; bits 0-11 (CRC, counter) belong to E2E. -2^35 is the one value clamped.
  if (w.position_q32 != -(kPositionRawMax + 1)) {
    NTOA_FUZZ_CHECK((out[1] & 0xF0u) == (in[1] & 0xF0u));
    NTOA_FUZZ_CHECK(std::memcmp(out + 2, in + 2, kJointStateBytes - 2) == 0);
  }
}

// Bytes 3.. are the data of the CRC-16 profile's frames (0..2: CRC and counter).
void check_joint_command(const std::uint8_t* p, std::size_t n) {
  if (n != kJointCommandBytes) return;
  std::uint8_t in[kJointCommandBytes];
  std::memcpy(in, p, n);
  const JointCommandWire w = decode_joint_command(in);
  std::uint8_t out[kJointCommandBytes];
  encode_joint_command(w, out);
  NTOA_FUZZ_CHECK(std::memcmp(out + 3, in + 3, kJointCommandBytes - 3) == 0);
}

void check_cell_messages(const std::uint8_t* p, std::size_t n) {
  if (n == kTaskSetpointBytes) {
    std::uint8_t out[kTaskSetpointBytes];
    encode_task_setpoint(decode_task_setpoint(p), out);
    NTOA_FUZZ_CHECK(std::memcmp(out + 3, p + 3, kTaskSetpointBytes - 7) == 0);  // [60..63] are zero on the wire
  }
  if (n == kObstacleUpdateBytes) {
    std::uint8_t out[kObstacleUpdateBytes];
    encode_obstacle_update(decode_obstacle_update(p), out);
    NTOA_FUZZ_CHECK(std::memcmp(out + 3, p + 3, kObstacleUpdateBytes - 3) == 0);
  }
}

void check_controller_state(const std::uint8_t* p, std::size_t n) {
  if (n != kControllerStateBytes) return;
  std::uint8_t in[kControllerStateBytes];
  std::memcpy(in, p, n);
  const ControllerStateWire w = decode_controller_state(in);
  std::uint8_t out[kControllerStateBytes];
  encode_controller_state(w, out);
  const ControllerStateWire again = decode_controller_state(out);
  NTOA_FUZZ_CHECK(again.state == w.state && again.fault == w.fault && again.step_status == w.step_status);
  NTOA_FUZZ_CHECK(again.rejected_frames == w.rejected_frames && again.overruns == w.overruns);
}

template <typename Checker>
struct CheckedStream {
  Checker checker;
  std::uint8_t last_accepted[64] = {};
  std::size_t last_length = 0;
  bool have_last = false;
};

template <typename Checker>
void check_e2e(std::uint16_t id, const std::uint8_t* p, std::size_t n, CheckedStream<Checker>& s) {
  constexpr bool kLong = std::is_same_v<Checker, E2eLongChecker>;
  const E2eStatus status = s.checker.check(p, n);
  if (n < (kLong ? kE2eLongHeaderBytes : 2)) {
    NTOA_FUZZ_CHECK(status == E2eStatus::too_short);
    return;
  }
  const bool accepted = status == E2eStatus::ok || status == E2eStatus::ok_some_lost;
  if (accepted) {
    // The CRC must be exactly what a protector with this data id writes for these bytes and counter.
    std::uint8_t copy[64];
    std::memcpy(copy, p, n);
    if constexpr (kLong) {
      E2eLongProtector(id).protect(copy, n, p[2]);
      NTOA_FUZZ_CHECK(copy[0] == p[0] && copy[1] == p[1]);
    } else {
      E2eProtector(id).protect(copy, n, static_cast<std::uint8_t>(p[1] & 0x0Fu));
      NTOA_FUZZ_CHECK(copy[0] == p[0]);
    }
    // The same frame again, straight after, is a repeat.
    NTOA_FUZZ_CHECK(!(s.have_last && s.last_length == n && std::memcmp(s.last_accepted, p, n) == 0));
    std::memcpy(s.last_accepted, p, n);
    s.last_length = n;
    s.have_last = true;
  }
  if (status == E2eStatus::wrong_sequence) {  // the controller resynchronises after a gap; so does the stream
    s.checker.resync();
    s.have_last = false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckedStream<E2eChecker> streams[2] = {{E2eChecker(kJointStateBase + 1, 3)}, {E2eChecker(kSyncId, 3)}};
  const std::uint16_t ids[2] = {kJointStateBase + 1, kSyncId};
  CheckedStream<E2eLongChecker> long_streams[3] = {{E2eLongChecker(kJointCommandId, 3)},
                                                   {E2eLongChecker(kTaskSetpointId, 3)},
                                                   {E2eLongChecker(kObstacleUpdateId, 3)}};
  const std::uint16_t long_ids[3] = {kJointCommandId, kTaskSetpointId, kObstacleUpdateId};
  std::size_t at = 0;
  for (int frames = 0; frames < 64 && at + 3 <= size; ++frames) {
    const auto id = static_cast<std::uint16_t>((data[at] | (data[at + 1] << 8)) & 0x7FF);
    std::size_t length = data[at + 2] % 65u;
    at += 3;
    if (length > size - at) length = size - at;
    const std::uint8_t* payload = data + at;
    at += length;
    check_joint_state(payload, length);
    check_joint_command(payload, length);
    check_controller_state(payload, length);
    check_cell_messages(payload, length);
    const int stream = id % 5;
    if (stream < 2)
      check_e2e(ids[stream], payload, length, streams[stream]);
    else
      check_e2e(long_ids[stream - 2], payload, length, long_streams[stream - 2]);
  }
  return 0;
}
