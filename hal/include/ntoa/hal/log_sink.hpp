// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/log_sink.hpp - where the firmware writes its rare event lines (state transitions, latched
// faults): a UART or semihosting console on a target, stderr on a host. Lines are short, NUL-terminated,
// without a newline, and written from the control loop: the sink must not block for long.
#pragma once

namespace ntoa::hal {

class LogSink {
 public:
  virtual void write_line(const char* line) = 0;

 protected:
  ~LogSink() = default;  // not deleted through the interface: no deleting destructor, no operator delete
};

}  // namespace ntoa::hal
