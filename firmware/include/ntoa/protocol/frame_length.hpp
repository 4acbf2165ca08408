// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/frame_length.hpp - the lengths a CAN frame may have on the wire (ISO 11898-1): classical
// 0..8 bytes; CAN FD 0..8, 12, 16, 20, 24, 32, 48 or 64 bytes (its data length codes). The message table,
// the bus-load arithmetic and the HAL's frames (hal/can_port.hpp) all take their lengths from here.
#pragma once

namespace ntoa::protocol {

// The smallest CAN FD length that holds `payload` bytes, or -1 above 64.
constexpr int fd_frame_bytes(int payload) {
  if (payload <= 8) return payload;
  const int sizes[] = {12, 16, 20, 24, 32, 48, 64};
  for (int s : sizes) {
    if (payload <= s) return s;
  }
  return -1;  // does not fit
}

constexpr bool is_legal_frame_length(int length, bool fd) {
  return length >= 0 && (fd ? fd_frame_bytes(length) == length : length <= 8);
}

}  // namespace ntoa::protocol
