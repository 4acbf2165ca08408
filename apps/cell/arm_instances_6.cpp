// SPDX-License-Identifier: Apache-2.0
// The firmware types of a cell's 6-joint arm in every scalar (arm_instances.hpp).
#include "ntoa/cell/arm_instances.hpp"

NTOA_ARM_INSTANCES(, 6)
