// SPDX-License-Identifier: Apache-2.0
// semihosting.cpp - the ARM semihosting calls (BKPT 0xAB: SYS_WRITE0, SYS_EXIT_EXTENDED with
// ADP_Stopped_ApplicationExit) and a decimal writer that needs no printf (semihosting.hpp).
#include "ntoa/hal/semihosting.hpp"

namespace ntoa::hal {

namespace {
std::uint32_t call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 __asm("r0") =
      op;  // NOLINT(cppcoreguidelines-init-variables): initialised; the check misreads register asm
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kApplicationExit = 0x20026;
}  // namespace

void semihosting_write(const char* text) { call(kSysWrite0, text); }

void semihosting_exit(int code) {
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(code)};
  call(kSysExitExtended, block);
  for (;;) {
  }
}

void semihosting_write_int(long long value) {
  char buf[24];
  int n = 0;
  const bool negative = value < 0;
  unsigned long long u =
      negative ? 0ull - static_cast<unsigned long long>(value) : static_cast<unsigned long long>(value);
  do {
    buf[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0 && n < 22);
  char out[24];
  int k = 0;
  if (negative) out[k++] = '-';
  while (n > 0) out[k++] = buf[--n];
  out[k] = '\0';
  semihosting_write(out);
}

}  // namespace ntoa::hal
