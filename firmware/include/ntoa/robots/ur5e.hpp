// SPDX-License-Identifier: Apache-2.0
// ntoa/robots/ur5e.hpp - Universal Robots UR5e from its published standard DH table, to the flange:
// d = [0.1625, 0, 0, 0.1333, 0.0997, 0.0996] m, a = [0, -0.425, -0.3922, 0, 0, 0] m,
// alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]. Data sheet: every joint +-360 deg at up to 180 deg/s.
// A 6-joint arm: a position task leaves a 3-dimensional null space, a pose task none.
#pragma once

#include "ntoa/kinematics/robot_spec.hpp"

namespace ntoa {

constexpr int kUr5eJoints = 6;
constexpr int kUr5eLinks = 6;

// The data sheet gives no acceleration limits: 10 rad/s^2 is assumed for every joint.
inline constexpr RobotSpec<kUr5eJoints, kUr5eLinks> kUr5eSpec{
    DhConvention::standard,
    {{{0, detail::kPi / 2, 0.1625, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0},
      {-0.425, 0, 0, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0},
      {-0.3922, 0, 0, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0},
      {0, detail::kPi / 2, 0.1333, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0},
      {0, -detail::kPi / 2, 0.0997, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0},
      {0, 0, 0.0996, 0, -2 * detail::kPi, 2 * detail::kPi, detail::kPi, 10.0}}},
    {},
    // Centre lines between consecutive frame origins: base column, upper arm, forearm and the three wrist offsets.
    {{frame_link(0, 1), frame_link(1, 2), frame_link(2, 3), frame_link(3, 4), frame_link(4, 5), frame_link(5, 6)}}};

template <typename Scalar>
using Ur5eModel = ModelOf<Scalar, kUr5eSpec>;

template <typename Scalar>
Ur5eModel<Scalar> ur5e_model() {
  return model_of<Scalar, kUr5eSpec>();
}

}  // namespace ntoa
