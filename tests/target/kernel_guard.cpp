// SPDX-License-Identifier: Apache-2.0
// Which Q31.32 implementation a Cortex-M build selects (fixed_point.hpp): run.cmake compiles this with
// each build's flags and the implementation it must get (EXPECT_THUMB2 = 1 or 0).
#include "ntoa/scalar/fixed_point.hpp"

static_assert(NTOA_FIXED_THUMB2 == EXPECT_THUMB2, "the fixed-point kernel guard selected the wrong implementation");
