// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/cell_reference.hpp - what a cell's controller is told to track at time t (app::TaskReference):
// the desired circle's r_d and r_d_dot of eq. (6) and, for a pose task, the orientation it holds
// (desired_tool_rotation: the path's, else the tool's initial one; omega_d = 0), in the controller's scalar.
#pragma once

#include "ntoa/app/task_reference.hpp"
#include "ntoa/cell/cell_config.hpp"
#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

namespace ntoa::cell {

class CellReference {
 public:
  explicit CellReference(const CellConfig& c) : path_(c.path), orientation_(quaternion_of(desired_tool_rotation(c))) {}

  template <typename Scalar, int TaskDim>
  app::TaskReference<Scalar, TaskDim> at(double t) const {
    app::TaskReference<Scalar, TaskDim> ref{scalar_cast<Scalar>(path_.position_m(t)),
                                            scalar_cast<Scalar>(path_.velocity_mps(t))};
    if constexpr (TaskDim == kPoseTask) ref.orientation.desired = quaternion_cast<Scalar>(orientation_);
    return ref;
  }

 private:
  CirclePath path_;
  UnitQuaternion<double> orientation_;
};

}  // namespace ntoa::cell
