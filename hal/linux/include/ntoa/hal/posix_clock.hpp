// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/posix_clock.hpp - the HAL clock on Linux: CLOCK_MONOTONIC in microseconds, and a periodic
// loop helper in the real-time style: absolute-time sleeps (clock_nanosleep, TIMER_ABSTIME) so lateness
// never accumulates, optional SCHED_FIFO priority and mlockall where permitted.
#pragma once

#include <cstdint>
#include <string>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::hal {

std::uint64_t monotonic_now_us();

// Final, never deleted through Clock (hal/README.md: the HAL has no virtual destructors).
class PosixClock final : public Clock {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
 public:
  std::uint64_t now_us() const override { return monotonic_now_us(); }
};

// Sleeps until an absolute CLOCK_MONOTONIC time (microseconds); returns at once if it has passed.
void sleep_until_us(std::uint64_t t_us);

// Asks for SCHED_FIFO at `priority` (1..99) and locks memory. Each that is refused (not root, no
// CAP_SYS_NICE / RLIMIT_MEMLOCK) is named in `note`, and the loop runs anyway with normal scheduling.
void request_realtime(int priority, std::string& note);

}  // namespace ntoa::hal
