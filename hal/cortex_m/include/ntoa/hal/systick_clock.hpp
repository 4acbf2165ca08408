// ntoa/hal/systick_clock.hpp - the HAL clock on a Cortex-M from the SysTick timer (ARMv7-M ARM, B3.3):
// a 24-bit down-counter on the processor clock, free-running with the largest reload. now_us() extends
// it to 64 bits by counting wraps between reads (read at least once per wrap: 0.67 s at 25 MHz), and
// ticks() gives the raw count difference the self-test turns into instructions (QEMU -icount).
#pragma once

#include <cstdint>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::hal {

class SysTickClock final : public Clock {
 public:
  explicit SysTickClock(std::uint32_t core_hz) : core_hz_(core_hz) {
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
  std::uint64_t now_us() const override { return ticks() * 1000000u / core_hz_; }

 private:
  static constexpr std::uint32_t kControl = 0xE000E010u, kLoad = 0xE000E014u, kValue = 0xE000E018u;
  static volatile std::uint32_t& reg(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }

  std::uint32_t core_hz_;
  mutable std::uint32_t last_ = 0x00FFFFFFu;
  mutable std::uint64_t elapsed_ = 0;
};

}  // namespace ntoa::hal
