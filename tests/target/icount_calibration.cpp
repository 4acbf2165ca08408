// SPDX-License-Identifier: Apache-2.0
// Calibrates the instruction measurement of target.Budget: runs a loop of exactly known length (written in
// assembly, so the compiler cannot change it) between two SysTick reads and prints the ticks and the
// instructions executed, and checks the factor the budget assumes: under -icount shift=0 one instruction
// takes 1 ns and SysTick counts the boards' 25 MHz processor clock, so one tick = 40 instructions.
#include <cstdint>

#include "ntoa/hal/semihosting.hpp"
#include "ntoa/hal/systick_clock.hpp"

namespace {

constexpr std::uint32_t kIterations = 100000;
constexpr long long kInstructionsPerTick = 40;  // tests/target/budget.py uses the same factor

// Three instructions per iteration (nop, subs, bne) plus the mov that loads the counter.
void known_loop(std::uint32_t n) {
  __asm__ volatile(
      "mov r0, %0\n"
      "1:\n"
      "nop\n"
      "subs r0, r0, #1\n"
      "bne 1b\n"
      :
      : "r"(n)
      : "r0", "cc");
}

}  // namespace

extern "C" int ntoa_app_main() {
  ntoa::hal::SysTickClock clock(25000000u);
  const std::uint64_t t0 = clock.ticks();
  known_loop(kIterations);
  const std::uint64_t t1 = clock.ticks();
  const long long instructions = 3 * static_cast<long long>(kIterations) + 1;
  const long long measured = static_cast<long long>(t1 - t0) * kInstructionsPerTick;
  // The two SysTick reads and the call add a few instructions: allow two ticks.
  const bool pass =
      measured >= instructions - 2 * kInstructionsPerTick && measured <= instructions + 2 * kInstructionsPerTick;
  ntoa::hal::semihosting_write("calibration: instructions ");
  ntoa::hal::semihosting_write_int(instructions);
  ntoa::hal::semihosting_write(", ticks ");
  ntoa::hal::semihosting_write_int(static_cast<long long>(t1 - t0));
  ntoa::hal::semihosting_write(pass ? ", CALIBRATION PASS\n" : ", CALIBRATION FAIL\n");
  return pass ? 0 : 1;
}
