// SPDX-License-Identifier: Apache-2.0
// Misuses of the Q31.32 type that must not compile (run.cmake compiles each CASE). CASE 0 is the control:
// the same file with the conversions asked for by name, which must compile.
#include "ntoa/scalar/fixed_math.hpp"

ntoa::Q32 use() {
#if CASE == 0
  const ntoa::Q32 x = ntoa::lit<ntoa::Q32>(0.5);
  const ntoa::Q32 y = ntoa::Q32(3) * ntoa::Q32::from_double(0.5);
  const ntoa::Q32 k = 2;  // integers are exact
  return x + y + k;
#elif CASE == 1
  ntoa::Q32 x = 0.5;  // would truncate to 0
  return x;
#elif CASE == 2
  return ntoa::Q32(3) * 0.5;  // would be 3 * 0
#elif CASE == 3
  const ntoa::Q32 k = 2.9f;  // would be 2
  return k;
#elif CASE == 4
  ntoa::Q32 x(1);
  x += 0.25;  // would add 0
  return x;
#elif CASE == 5
  return ntoa::Q32(true);  // a flag is not a number
#endif
}
