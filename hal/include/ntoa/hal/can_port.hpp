// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/can_port.hpp - the CAN port the firmware application talks through: send and non-blocking
// receive of classical and CAN FD frames, and the bus state. Ports: loopback (in-process, tests and
// simulator), linux (SocketCAN), cortex_m (QEMU mps2 boards: the self-test uses loopback).
//
// Dynamic polymorphism on purpose: the application is compiled once against this interface and the port
// is chosen by whoever builds the image; one virtual call per frame costs nanoseconds against a control
// step of microseconds, and no RTTI is needed (docs/design.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/frame_length.hpp"

namespace ntoa::hal {

using protocol::fd_frame_bytes;  // frame lengths: ntoa/protocol/frame_length.hpp
using protocol::is_legal_frame_length;

struct CanFrame {
  static constexpr int kMaxData = 64;
  std::uint32_t id = 0;     // 11-bit base identifier
  std::uint8_t length = 0;  // bytes on the wire: 0..8 classical; FD: a legal FD length (fd_frame_bytes)
  bool fd = false;
  std::uint8_t data[kMaxData] = {};
  std::uint64_t timestamp_us = 0;  // receive time where the port provides it

  bool is_valid() const { return id <= 0x7FFu && is_legal_frame_length(length, fd); }
};

// The frame that carries `payload`: an FD payload between two legal lengths is padded with zero bytes up
// to the next one (a 30-byte payload leaves as a 32-byte frame), as the DBC describes it. A payload no
// frame can carry (over 8 bytes classical, over 64 FD) gives a frame with no legal length, which every
// port's send() refuses (invalid_frame) rather than send part of it.
inline CanFrame make_frame(std::uint32_t id, const std::uint8_t* payload, std::size_t bytes, bool fd) {
  constexpr std::uint8_t kNoLegalLength = 0xFF;
  CanFrame f;
  f.id = id;
  f.fd = fd;
  const std::size_t limit = fd ? CanFrame::kMaxData : 8;
  if (bytes > limit) {
    f.length = kNoLegalLength;
    return f;
  }
  f.length = static_cast<std::uint8_t>(fd ? fd_frame_bytes(static_cast<int>(bytes)) : static_cast<int>(bytes));
  for (std::size_t i = 0; i < bytes; ++i) f.data[i] = payload[i];
  return f;
}

enum class CanStatus : std::uint8_t { ok, would_block, tx_full, bus_off, invalid_frame };
enum class BusState : std::uint8_t { error_active, error_passive, bus_off };

class CanPort {
 public:
  virtual CanStatus send(const CanFrame& frame) = 0;
  // Non-blocking: would_block when nothing is waiting.
  virtual CanStatus receive(CanFrame& frame) = 0;
  virtual BusState bus_state() const = 0;

 protected:
  ~CanPort() = default;  // not deleted through the interface: no deleting destructor, no operator delete
};

class Clock {
 public:
  virtual std::uint64_t now_us() const = 0;  // monotonic

 protected:
  ~Clock() = default;  // not deleted through the interface: no deleting destructor, no operator delete
};

}  // namespace ntoa::hal
