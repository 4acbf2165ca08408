// SPDX-License-Identifier: Apache-2.0
// ntoa-controller's cycles for arms of 6, 7 and 8 joints (controller_run.hpp; the loop types themselves are
// compiled once, in ntoa::cell's arm_instances_J.cpp).
#include "controller_run.hpp"

template int ntoa::controller::run_arm<6>(const Options&, const cell::CellConfig&, const cell::ArmModel<6>&);
template int ntoa::controller::run_arm<7>(const Options&, const cell::CellConfig&, const cell::ArmModel<7>&);
template int ntoa::controller::run_arm<8>(const Options&, const cell::CellConfig&, const cell::ArmModel<8>&);
