// SPDX-License-Identifier: Apache-2.0
// On-target check of the Thumb-2 fixed-point kernels (fixed_point.hpp, fixed_detail::thumb2): Q31.32
// sums, differences and products through the operators against the portable definitions that the host
// tests hold to exact 128-bit references, on the edges of every short path and on pseudo-random operands
// of every magnitude, comparing the result and the saturation flag. Prints the number of cases and
// FIXED KERNELS PASS, or the first mismatch and FIXED KERNELS FAIL; exits with 0 / 1.
#include <cstdint>

#include "ntoa/hal/semihosting.hpp"
#include "ntoa/scalar/fixed_point.hpp"

#if !NTOA_FIXED_THUMB2
#error \
    "every Cortex-M target of this project is Thumb-2 M-profile, little-endian, built by GCC >= 11: the kernels must be in this build"
#endif

namespace {

using Q = ntoa::Fixed<32>;

struct Operation {
  const char* name;
  Q (*kernel)(Q, Q);
  std::int64_t (*reference)(std::int64_t, std::int64_t);
};

const Operation kOperations[] = {
    {"add", [](Q a, Q b) { return a + b; }, [](std::int64_t a, std::int64_t b) { return Q::add_raw_portable(a, b); }},
    {"sub", [](Q a, Q b) { return a - b; }, [](std::int64_t a, std::int64_t b) { return Q::add_raw_portable(a, -b); }},
    {"mul", [](Q a, Q b) { return a * b; }, [](std::int64_t a, std::int64_t b) { return Q::mul_raw_portable(a, b); }},
};

constexpr std::int64_t kOne = Q::kOne;
constexpr std::int64_t kEdges[] = {0,
                                   1,
                                   -1,
                                   2,
                                   -2,
                                   kOne,
                                   -kOne,
                                   kOne - 1,
                                   kOne + 1,
                                   -kOne - 1,
                                   -kOne + 1,
                                   kOne / 2,
                                   -kOne / 2,
                                   kOne / 2 + 1,
                                   -kOne / 2 - 1,
                                   3 * kOne - 1,
                                   Q::kMaxRaw,
                                   Q::kMinRaw,
                                   Q::kMaxRaw - 1,
                                   Q::kMinRaw + 1,
                                   Q::kMinRaw + kOne - 1,
                                   Q::kMinRaw + kOne,
                                   Q::kMaxRaw - kOne + 1,
                                   std::int64_t{1} << 62,
                                   -(std::int64_t{1} << 62)};
constexpr int kEdgeCount = static_cast<int>(sizeof(kEdges) / sizeof(kEdges[0]));
constexpr int kOperandCount = 400;

std::uint64_t g_random_state = 0x9E3779B97F4A7C15u;
std::uint64_t next_random() {  // xorshift64*
  g_random_state ^= g_random_state >> 12;
  g_random_state ^= g_random_state << 25;
  g_random_state ^= g_random_state >> 27;
  return g_random_state * 0x2545F4914F6CDD1Du;
}

// Magnitudes below 2^(bits + 1) for bits uniform in 0..62: from one ulp to the whole range.
std::int64_t random_operand() {
  const auto bits = static_cast<int>(next_random() % 63);
  const auto magnitude = static_cast<std::int64_t>(next_random() >> (63 - bits));
  return (next_random() & 1) != 0 ? magnitude : -magnitude;
}

std::int64_t g_operands[kOperandCount];

bool agrees(const Operation& op, std::int64_t a, std::int64_t b) {
  Q::clear_saturation();
  const std::int64_t want = op.reference(a, b);
  const bool want_flag = Q::saturation_occurred();
  Q::clear_saturation();
  const std::int64_t got = op.kernel(Q::from_raw(a), Q::from_raw(b)).raw();
  const bool got_flag = Q::saturation_occurred();
  if (got == want && got_flag == want_flag) return true;
  ntoa::hal::semihosting_write(op.name);
  ntoa::hal::semihosting_write(" differs for raw ");
  ntoa::hal::semihosting_write_int(a);
  ntoa::hal::semihosting_write(", ");
  ntoa::hal::semihosting_write_int(b);
  ntoa::hal::semihosting_write(": got ");
  ntoa::hal::semihosting_write_int(got);
  ntoa::hal::semihosting_write(got_flag ? " (saturated), want " : ", want ");
  ntoa::hal::semihosting_write_int(want);
  ntoa::hal::semihosting_write(want_flag ? " (saturated)\n" : "\n");
  return false;
}

}  // namespace

extern "C" int ntoa_app_main() {
  for (int i = 0; i < kOperandCount; ++i) g_operands[i] = i < kEdgeCount ? kEdges[i] : random_operand();
  long long cases = 0;
  for (const Operation& op : kOperations) {
    for (std::int64_t a : g_operands) {
      for (std::int64_t b : g_operands) {
        if (!agrees(op, a, b)) {
          ntoa::hal::semihosting_write("FIXED KERNELS FAIL\n");
          return 1;
        }
        ++cases;
      }
    }
  }
  ntoa::hal::semihosting_write_int(cases);
  ntoa::hal::semihosting_write(" cases agree with the portable definitions\nFIXED KERNELS PASS\n");
  return 0;
}
