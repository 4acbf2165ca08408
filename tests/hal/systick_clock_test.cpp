// SPDX-License-Identifier: Apache-2.0
// The Cortex-M SysTick clock's conversion of ticks to microseconds (ticks_to_us), on the host: exact
// against a 128-bit reference for every core clock a controller runs at, from the first tick to ten years
// and to the last 64-bit tick count.
#include "ntoa/hal/systick_clock.hpp"

#include <cstdint>

#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {

__extension__ using u128 = unsigned __int128;

std::uint64_t exact_us(std::uint64_t ticks, std::uint32_t hz) {
  return static_cast<std::uint64_t>(static_cast<u128>(ticks) * 1000000u / hz);
}

}  // namespace

TEST_GROUP(SysTickClock){};

TEST(SysTickClock, MicrosecondsAreExactForTenYearsAtAnyCoreClock) {
  ntoa::test::Random rng(42);
  for (const std::uint32_t hz : {1000000u, 25000000u, 72000000u, 168000000u, 480000000u, 1000000000u, 4294967295u}) {
    const std::uint64_t ten_years = static_cast<std::uint64_t>(hz) * 86400u * 3653u;
    const std::uint64_t edges[] = {0, 1, hz - 1u, hz, hz + 1u, ten_years - 1u, ten_years, ten_years + 1u, UINT64_MAX};
    for (const std::uint64_t t : edges) CHECK_TRUE(ntoa::hal::ticks_to_us(t, hz) == exact_us(t, hz));
    for (int k = 0; k < 10000; ++k) {
      const auto t = static_cast<std::uint64_t>(rng.uniform(0.0, 1.0) * static_cast<double>(ten_years));
      CHECK_TRUE(ntoa::hal::ticks_to_us(t, hz) == exact_us(t, hz));
    }
    // Ten years on the clock read as ten years (3653 days), to the microsecond.
    CHECK_TRUE(ntoa::hal::ticks_to_us(ten_years, hz) == 3653ull * 86400u * 1000000u);
  }
}
