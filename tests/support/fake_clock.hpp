// SPDX-License-Identifier: Apache-2.0
// fake_clock.hpp - the one HAL clock the tests drive by hand: every reading first advances the time by the
// step (0: a clock that stands still), so a loop's compute time reads as one step per cycle; set_us() and
// advance() move it between readings.
#pragma once

#include <cstdint>

#include "ntoa/hal/can_port.hpp"  // hal::Clock

namespace ntoa::test {

class FakeClock final : public hal::Clock {
 public:
  explicit FakeClock(std::uint64_t step_us = 0) : step_us_(step_us) {}

  std::uint64_t now_us() const override { return now_us_ += step_us_; }
  void set_us(std::uint64_t t_us) { now_us_ = t_us; }
  void advance(std::uint64_t us) { now_us_ += us; }
  void set_step_us(std::uint64_t step_us) { step_us_ = step_us; }

 private:
  mutable std::uint64_t now_us_ = 0;  // a reading advances it: mutable behind the const interface
  std::uint64_t step_us_;
};

}  // namespace ntoa::test
