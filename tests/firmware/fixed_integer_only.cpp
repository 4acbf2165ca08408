// SPDX-License-Identifier: Apache-2.0
// One fixed-point control step compiled alone: tests/firmware/check_no_float.cmake disassembles it and
// fails on any floating-point instruction (the Q31.32 build must be integer-only).
#include "ntoa/ntoa.hpp"
// Every feature: the damper mode's solver and distance branches are in the step's code too.
using C = ntoa::NtoaController<ntoa::Pa10Model<ntoa::Q32>, 2, ntoa::kPositionTask, ntoa::controller_feature::kAll>;
ntoa::StepResult<ntoa::Q32, 7> fixed_step(C& c, const ntoa::StepInput<ntoa::Q32, 7>& in, ntoa::Q32 dt) {
  return c.step(in, dt);
}
