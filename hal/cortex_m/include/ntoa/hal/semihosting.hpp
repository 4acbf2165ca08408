// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/semihosting.hpp - the ARM semihosting console and exit (the debugger or QEMU with
// -semihosting carries them): BKPT 0xAB with the operation in r0 and its argument in r1. A LogSink
// writing through it, for the control loop's event lines.
#pragma once

#include <cstdint>

#include "ntoa/hal/log_sink.hpp"

namespace ntoa::hal {

void semihosting_write(const char* text);      // SYS_WRITE0
[[noreturn]] void semihosting_exit(int code);  // SYS_EXIT_EXTENDED: the host sees `code`

// Small formatting without printf: a signed integer in decimal.
void semihosting_write_int(long long value);

// Final, never deleted through LogSink (see hal/README.md: no virtual destructors in the HAL).
class SemihostingLog final : public LogSink {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
 public:
  void write_line(const char* line) override {
    semihosting_write(line);
    semihosting_write("\n");
  }
};

}  // namespace ntoa::hal
