// SPDX-License-Identifier: Apache-2.0
// recording_port.hpp - a CAN port in front of another that keeps a copy of every frame sent through it,
// before the port below judges it: a test sees what a node tried to send, legal or not.
#pragma once

#include <vector>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::test {

class RecordingPort final : public hal::CanPort {
 public:
  explicit RecordingPort(hal::CanPort& below) : below_(below) {}
  hal::CanStatus send(const hal::CanFrame& frame) override {
    sent.push_back(frame);
    return below_.send(frame);
  }
  hal::CanStatus receive(hal::CanFrame& frame) override { return below_.receive(frame); }
  hal::BusState bus_state() const override { return below_.bus_state(); }

  std::vector<hal::CanFrame> sent;

 private:
  hal::CanPort& below_;
};

}  // namespace ntoa::test
