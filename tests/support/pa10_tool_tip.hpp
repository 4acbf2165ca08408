// SPDX-License-Identifier: Apache-2.0
// The PA10's tool tip f(theta) in double, for tests that aim a target near the arm.
#pragma once

#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"

namespace ntoa::test {

inline Vector3<double> pa10_tool_tip(const Vector<double, 7>& theta) {
  ChainPose<double, 7> pose;
  forward_kinematics(pa10_model<double>(), theta, pose);
  return pose.end_effector_m();
}

}  // namespace ntoa::test
