// SPDX-License-Identifier: Apache-2.0
// pa10_loops.hpp - the PA10's position-task controller and control loop (double, one obstacle) that the loop's and
// the cell's tests run (loop_rig.hpp, cell_rig.hpp), compiled once in pa10_loops.cpp instead of in each of their
// translation units, as apps/cell/arm_instances.hpp does for the cell's arms.
#pragma once

#include "ntoa/app/control_loop.hpp"
#include "ntoa/robots/pa10.hpp"

// EXTERN is `extern` for the declarations below and empty for the definitions in pa10_loops.cpp.
#define NTOA_TEST_PA10_LOOPS(EXTERN)                                                           \
  EXTERN template class ntoa::NtoaController<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask>; \
  EXTERN template class ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask>;

NTOA_TEST_PA10_LOOPS(extern)
