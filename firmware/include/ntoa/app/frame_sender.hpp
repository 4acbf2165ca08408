// SPDX-License-Identifier: Apache-2.0
// ntoa/app/frame_sender.hpp - the loop's port and its one way onto the bus: a frame built from a payload and
// sent; a send the port refuses is counted, never retried within the cycle (the next cycle sends afresh).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::app {

class FrameSender {
 public:
  explicit FrameSender(hal::CanPort& port) : port_(port) {}

  void send(std::uint16_t id, const std::uint8_t* payload, std::size_t length, bool fd) {
    if (port_.send(hal::make_frame(id, payload, length, fd)) != hal::CanStatus::ok && failures_ < UINT32_MAX)
      ++failures_;
  }
  std::uint32_t failures() const { return failures_; }
  hal::CanPort& port() { return port_; }

 private:
  hal::CanPort& port_;
  std::uint32_t failures_ = 0;
};

}  // namespace ntoa::app
