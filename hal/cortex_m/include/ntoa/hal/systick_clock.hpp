// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/systick_clock.hpp - the HAL clock on a Cortex-M from the SysTick timer (ARMv7-M ARM, B3.3):
// a 24-bit down-counter on the processor clock, free-running with the largest reload. now_us() extends
// it to 64 bits by counting wraps between reads (read at least once per wrap: 0.67 s at 25 MHz, 35 ms at
// 480 MHz; a control loop reads it every cycle), and ticks() gives the raw count difference the self-test
// turns into instructions (QEMU -icount). Microseconds are exact for every 64-bit tick count
// (ticks_to_us), so the clock lasts until the tick count wraps: 2^64 / core_hz, 1,218 years at 480 MHz,
// 136 years at the largest core_hz, 2^32 - 1 Hz. A core_hz of 0 is taken as 1 Hz.
#pragma once

#include <cstdint>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::hal {

// floor(ticks * 1e6 / core_hz) without the product: whole seconds and the remainder are scaled apart, so
// the result is exact for every 64-bit tick count (ticks * 1e6 itself would wrap after 8.5 days at 25 MHz).
constexpr std::uint64_t ticks_to_us(std::uint64_t ticks, std::uint32_t core_hz) {
  return ticks / core_hz * 1000000u + ticks % core_hz * 1000000u / core_hz;
}

class SysTickClock final : public Clock {
 public:
  explicit SysTickClock(std::uint32_t core_hz) : core_hz_(core_hz == 0 ? 1u : core_hz) {
    reg(kLoad) = 0x00FFFFFFu;
    reg(kValue) = 0;
    reg(kControl) = 0x5u;  // processor clock, no interrupt, enabled
  }

  // Elapsed ticks since construction, 64-bit.
  std::uint64_t ticks() const {
    const std::uint32_t now = reg(kValue) & 0x00FFFFFFu;
    elapsed_ += (last_ - now) & 0x00FFFFFFu;  // down-counter: elapsed = last - now (mod 2^24)
    last_ = now;
    return elapsed_;
  }
  std::uint64_t now_us() const override { return ticks_to_us(ticks(), core_hz_); }

 private:
  static constexpr std::uint32_t kControl = 0xE000E010u, kLoad = 0xE000E014u, kValue = 0xE000E018u;
  static volatile std::uint32_t& reg(std::uint32_t address) {
    return *reinterpret_cast<volatile std::uint32_t*>(address);
  }

  std::uint32_t core_hz_;
  mutable std::uint32_t last_ = 0x00FFFFFFu;
  mutable std::uint64_t elapsed_ = 0;
};

}  // namespace ntoa::hal
