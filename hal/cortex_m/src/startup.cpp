// Startup for ARMv7-M (Cortex-M3/M4/M7), from the ARMv7-M Architecture Reference Manual: the vector table
// holds the initial stack pointer and the reset handler; reset copies .data from flash, zeroes .bss,
// enables the FPU where the build uses one (CPACR: full access to CP10/CP11), runs the static
// constructors and calls ntoa_app_main(); its return value ends the program through semihosting.
#include <cstdint>

#include "ntoa/hal/semihosting.hpp"

extern "C" {
extern std::uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int ntoa_app_main();  // the image's entry point (C++ forbids calling main)
void ntoa_reset_handler();
void ntoa_fault_handler();
}

void ntoa_fault_handler() {
  ntoa::hal::semihosting_write("FAIL: hard fault\n");
  ntoa::hal::semihosting_exit(3);
}

void ntoa_reset_handler() {
  const std::uint32_t* src = &__data_load;
  for (std::uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
#if defined(__ARM_FP)
  volatile std::uint32_t& cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);  // CP10, CP11: full access
  __asm volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  ntoa::hal::semihosting_exit(ntoa_app_main());
}

// Initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault; the rest unused by the self-test.
using Handler = void (*)();
extern "C" const Handler ntoa_vectors[16] __attribute__((section(".vectors"), used)) = {
    reinterpret_cast<Handler>(&__stack_top), ntoa_reset_handler, ntoa_fault_handler, ntoa_fault_handler,
    ntoa_fault_handler, ntoa_fault_handler, ntoa_fault_handler, nullptr, nullptr, nullptr, nullptr,
    ntoa_fault_handler, ntoa_fault_handler, nullptr, ntoa_fault_handler, ntoa_fault_handler};
