// SPDX-License-Identifier: Apache-2.0
// pa10_loops.cpp - the one definition of the PA10 controller and loop the loop's and the cell's tests run.
#include "pa10_loops.hpp"

NTOA_TEST_PA10_LOOPS()
