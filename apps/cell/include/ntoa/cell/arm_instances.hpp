// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/arm_instances.hpp - the firmware types every host program uses for a cell's arm, compiled once:
// NtoaController (eqs. 5-7) and app::ControlLoop, each for the position and the pose task, for the cell's arm types
// (cell::ArmModel in each scalar) of 6, 7 and 8 joints. The explicit instantiations live in
// arm_instances_J.cpp (one translation unit per joint count, so they compile in parallel); every program
// that includes this header uses them instead of compiling its own copies.
#pragma once

#include "ntoa/app/control_loop.hpp"
#include "ntoa/cell/cell_config.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

namespace ntoa::cell {

// The arm of `Joints` in the controller's scalar: the host's link capacity; the controller has every feature
// (the damper mode included).
template <typename Scalar, int Joints>
using ArmControllerModel = RobotModel<Scalar, Joints, kMaxArmLinks>;

template <typename Scalar, int Joints, int TaskDim = kPositionTask>
using ArmController =
    NtoaController<ArmControllerModel<Scalar, Joints>, kMaxObstacles, TaskDim, controller_feature::kAll>;

template <typename Scalar, int Joints, int TaskDim = kPositionTask>
using ArmLoop = app::ControlLoop<ArmControllerModel<Scalar, Joints>, kMaxObstacles, TaskDim, controller_feature::kAll>;

}  // namespace ntoa::cell

// EXTERN is `extern` for the declarations below and empty for the definitions in arm_instances_J.cpp.
#define NTOA_ARM_INSTANCES_OF(EXTERN, JOINTS, SCALAR)                                          \
  EXTERN template class ntoa::NtoaController<ntoa::cell::ArmControllerModel<SCALAR, JOINTS>,   \
                                             ntoa::cell::kMaxObstacles, ntoa::kPositionTask,   \
                                             ntoa::controller_feature::kAll>;                  \
  EXTERN template class ntoa::NtoaController<ntoa::cell::ArmControllerModel<SCALAR, JOINTS>,   \
                                             ntoa::cell::kMaxObstacles, ntoa::kPoseTask,       \
                                             ntoa::controller_feature::kAll>;                  \
  EXTERN template class ntoa::app::ControlLoop<ntoa::cell::ArmControllerModel<SCALAR, JOINTS>, \
                                               ntoa::cell::kMaxObstacles, ntoa::kPositionTask, \
                                               ntoa::controller_feature::kAll>;                \
  EXTERN template class ntoa::app::ControlLoop<ntoa::cell::ArmControllerModel<SCALAR, JOINTS>, \
                                               ntoa::cell::kMaxObstacles, ntoa::kPoseTask,     \
                                               ntoa::controller_feature::kAll>;
#define NTOA_ARM_INSTANCES(EXTERN, JOINTS)      \
  NTOA_ARM_INSTANCES_OF(EXTERN, JOINTS, double) \
  NTOA_ARM_INSTANCES_OF(EXTERN, JOINTS, float)  \
  NTOA_ARM_INSTANCES_OF(EXTERN, JOINTS, ntoa::Q32)

NTOA_ARM_INSTANCES(extern, 6)
NTOA_ARM_INSTANCES(extern, 7)
NTOA_ARM_INSTANCES(extern, 8)
