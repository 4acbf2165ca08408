// SPDX-License-Identifier: Apache-2.0
// ntoa/control/controller_workspace.hpp - the scratch space of one controller evaluation: the SVD
// (also the next step's warm start), the chain's pose, the task Jacobian, the critical points and, in the
// damper mode, the clearance solver.
#pragma once

#include "ntoa/avoidance/clearance_constraint.hpp"
#include "ntoa/avoidance/critical_points.hpp"
#include "ntoa/control/step_result.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/linalg/jacobi_svd.hpp"

namespace ntoa {

template <typename Scalar, int Joints, bool Clearance>
struct ClearanceScratch {
  ClearanceSolver<Scalar, Joints> clearance{};
};
template <typename Scalar, int Joints>
struct ClearanceScratch<Scalar, Joints, false> {};  // an empty base: no byte of RAM without the feature

// The scratch space of one evaluation. Its SVD is also the warm start of the next: Jacobi sweeps begin
// from the factor it holds (jacobi_svd.hpp); so is the clearance solver's active set (dense_qp.hpp).
template <typename Model, int MaxObstacles, int TaskDim = kPositionTask, bool Clearance = true>
struct ControllerWorkspace : ClearanceScratch<typename Model::scalar_type, Model::kJoints, Clearance> {
  using Scalar = typename Model::scalar_type;
  JacobiSvd<Scalar, TaskDim, Model::kJoints> svd{};
  ChainPose<Scalar, Model::kJoints, Model::kFeatures> pose{};
  Matrix<Scalar, TaskDim, Model::kJoints> jacobian = Matrix<Scalar, TaskDim, Model::kJoints>::Zero();
  CriticalPointSet<Scalar, Model::kLinks, MaxObstacles> critical{};
};

}  // namespace ntoa
