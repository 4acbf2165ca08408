// SPDX-License-Identifier: Apache-2.0
// ntoa/app/countdown.hpp - a periodic event counted down in cycles: due once every `every` cycles, at the cycle
// counts that are multiples of it (as cycles % every == 0 would be), without a 64-bit modulo per cycle (a
// libgcc division on a 32-bit core, on the loop's critical path).
#pragma once

#include <cstdint>

namespace ntoa::app {

class Countdown {
 public:
  // Due next at the first multiple of `every` at or after `cycles`.
  void start(std::uint64_t cycles, int every) {
    const auto n = static_cast<std::uint64_t>(every);
    left_ = static_cast<std::uint32_t>((n - cycles % n) % n);
  }
  void due_now() { left_ = 0; }
  // True when due this cycle, and counts down to the next.
  bool due(int every) {
    if (left_ != 0) {
      --left_;
      return false;
    }
    left_ = static_cast<std::uint32_t>(every - 1);
    return true;
  }

 private:
  std::uint32_t left_ = 0;
};

}  // namespace ntoa::app
