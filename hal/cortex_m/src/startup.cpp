// SPDX-License-Identifier: Apache-2.0
// Startup for ARMv7-M (Cortex-M3/M4/M7), from the ARMv7-M Architecture Reference Manual: the vector table
// holds the initial stack pointer and the reset handler; reset copies .data from flash, zeroes .bss,
// enables the FPU where the build uses one (CPACR: full access to CP10/CP11), runs the static
// constructors and calls ntoa_app_main(); its return value ends the program through semihosting.
#include <cstddef>
#include <cstdint>

#include "ntoa/hal/semihosting.hpp"

// The linker script's symbols: their names are the linker's (reserved identifiers by design); they mark
// region bounds, so they are declared as arrays and only their addresses are used.
extern "C" {
// NOLINTNEXTLINE(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp,cppcoreguidelines-avoid-non-const-global-variables)
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __stack_top[];
// NOLINTNEXTLINE(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp,cppcoreguidelines-avoid-non-const-global-variables)
extern void (*__init_array_start[])();
// NOLINTNEXTLINE(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp,cppcoreguidelines-avoid-non-const-global-variables)
extern void (*__init_array_end[])();
int ntoa_app_main();  // the image's entry point (C++ forbids calling main)
void ntoa_reset_handler();
void ntoa_fault_handler();
}

void ntoa_fault_handler() {
  ntoa::hal::semihosting_write("FAIL: hard fault\n");
  ntoa::hal::semihosting_exit(3);
}

namespace {
// Bytes from one linker bound to another, as integers: the bounds belong to different symbols, so the
// pointers themselves are never compared.
std::size_t bytes_between(const void* begin, const void* end) {
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
  const std::uintptr_t from = reinterpret_cast<std::uintptr_t>(begin), to = reinterpret_cast<std::uintptr_t>(end);
  return to - from;
}
}  // namespace

void ntoa_reset_handler() {
  const std::size_t data_words = bytes_between(__data_start, __data_end) / sizeof(std::uint32_t);
  for (std::size_t i = 0; i < data_words; ++i) __data_start[i] = __data_load[i];
  const std::size_t bss_words = bytes_between(__bss_start, __bss_end) / sizeof(std::uint32_t);
  for (std::size_t i = 0; i < bss_words; ++i) __bss_start[i] = 0;
#if defined(__ARM_FP)
  // A memory-mapped system register: an address is all there is to cast from.
  volatile std::uint32_t& cpacr =
      *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
  cpacr = cpacr | (0xFu << 20);                                 // CP10, CP11: full access
  __asm volatile("dsb\n isb" ::: "memory");
#endif
  const std::size_t constructors = bytes_between(__init_array_start, __init_array_end) / sizeof(__init_array_start[0]);
  for (std::size_t i = 0; i < constructors; ++i) __init_array_start[i]();
  ntoa::hal::semihosting_exit(ntoa_app_main());
}

// Initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault; the rest unused by the self-test.
using Handler = void (*)();
extern "C" const Handler ntoa_vectors[16] __attribute__((section(".vectors"), used)) = {
    // Entry 0 is the initial stack pointer, an address in a table of handlers (ARMv7-M B1.5.3).
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
    reinterpret_cast<Handler>(__stack_top),
    ntoa_reset_handler,
    ntoa_fault_handler,
    ntoa_fault_handler,
    ntoa_fault_handler,
    ntoa_fault_handler,
    ntoa_fault_handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    ntoa_fault_handler,
    ntoa_fault_handler,
    nullptr,
    ntoa_fault_handler,
    ntoa_fault_handler};
