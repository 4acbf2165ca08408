// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/socketcan_port.hpp - the CanPort over Linux SocketCAN: a raw CAN socket (PF_CAN, SOCK_RAW,
// CAN_RAW) bound to a named interface (vcan0, can0), CAN FD frames enabled (CAN_RAW_FD_FRAMES), receive
// filters for the protocol's ids, error frames (CAN_RAW_ERR_FILTER) mapped to the HAL's bus state,
// kernel receive timestamps (SO_TIMESTAMP through recvmsg), non-blocking receive. A small fixed ring lets
// a caller wait for frames (wait_until) before the application drains them through receive().
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::hal {

enum class OpenStatus : std::uint8_t { ok, no_kernel_can_support, no_such_interface, interface_down, not_can, failed };
const char* to_string(OpenStatus s);

struct CanFilterSpec {
  std::uint32_t id;
  std::uint32_t mask;  // 0x7FF: exactly this id
};

struct SocketCanCounters {
  std::uint64_t received = 0, sent = 0, error_frames = 0, send_would_block = 0, truncated = 0, ring_overflows = 0;
};

// Final, never deleted through CanPort (hal/README.md: the HAL has no virtual destructors).
class SocketCanPort final : public CanPort {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
 public:
  SocketCanPort() = default;
  ~SocketCanPort();
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;
  SocketCanPort(SocketCanPort&&) = delete;  // owns a socket descriptor: neither copied nor moved
  SocketCanPort& operator=(SocketCanPort&&) = delete;

  // Opens and binds; on failure `error` says what and how to fix it in one line.
  OpenStatus open(const std::string& interface, const CanFilterSpec* filters, int filter_count, std::string& error);
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  CanStatus send(const CanFrame& frame) override;
  CanStatus receive(CanFrame& frame) override;  // from the ring first, then the socket
  BusState bus_state() const override { return state_; }

  // Reads frames into the ring until `done(frame)` says so or the monotonic deadline passes.
  // Returns false on deadline. `done` sees each frame as it arrives (for "all drives answered" tests).
  template <typename Done>
  bool wait_until(std::uint64_t deadline_us, Done done) {
    for (;;) {
      CanFrame f;
      while (read_socket(f)) {
        push(f);
        if (done(f)) return true;
      }
      if (!wait_readable(deadline_us)) return false;
    }
  }

  // True when a frame waits to be received, in the ring or on the socket (read into the ring, not lost).
  bool frames_waiting() {
    return count_ > 0 || wait_until(0, [](const CanFrame&) { return true; });
  }

  const SocketCanCounters& counters() const { return counters_; }

 private:
  bool read_socket(CanFrame& frame);
  bool wait_readable(std::uint64_t deadline_us) const;
  void push(const CanFrame& f);
  void on_error_frame(std::uint32_t can_id, const std::uint8_t* data);

  static constexpr std::size_t kRing = 128;
  int fd_ = -1;
  BusState state_ = BusState::error_active;
  std::array<CanFrame, kRing> ring_{};
  std::size_t head_ = 0, count_ = 0;
  SocketCanCounters counters_{};
};

}  // namespace ntoa::hal
