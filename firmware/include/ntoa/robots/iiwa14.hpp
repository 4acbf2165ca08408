// SPDX-License-Identifier: Apache-2.0
// ntoa/robots/iiwa14.hpp - KUKA LBR iiwa 14 R820 from its public standard DH table (flange, no tool):
// a = 0, alpha = [-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0], d = [0.36, 0, 0.42, 0, 0.40, 0, 0.126] m,
// range +-[170, 120, 170, 120, 170, 120, 175] deg, speeds [85, 85, 100, 75, 130, 135, 135] deg/s.
#pragma once

#include "ntoa/kinematics/robot_spec.hpp"

namespace ntoa {

// The data sheet gives no acceleration limits: 5 rad/s^2 is assumed for every joint.
inline constexpr RobotSpec<7, 4> kIiwa14Spec{
    DhConvention::standard,
    {{{0, -detail::kPi / 2, 0.36, 0, -degrees(170), degrees(170), degrees(85), 5.0},
      {0, detail::kPi / 2, 0, 0, -degrees(120), degrees(120), degrees(85), 5.0},
      {0, detail::kPi / 2, 0.42, 0, -degrees(170), degrees(170), degrees(100), 5.0},
      {0, -detail::kPi / 2, 0, 0, -degrees(120), degrees(120), degrees(75), 5.0},
      {0, -detail::kPi / 2, 0.40, 0, -degrees(170), degrees(170), degrees(130), 5.0},
      {0, detail::kPi / 2, 0, 0, -degrees(120), degrees(120), degrees(135), 5.0},
      {0, 0, 0.126, 0, -degrees(175), degrees(175), degrees(135), 5.0}}},
    {},
    {{z_link(0, 0.36), z_link(2, 0.42), z_link(4, 0.40), z_link(6, 0.126)}}};

template <typename Scalar>
using Iiwa14Model = ModelOf<Scalar, kIiwa14Spec>;

template <typename Scalar>
Iiwa14Model<Scalar> iiwa14_model() {
  return model_of<Scalar, kIiwa14Spec>();
}

}  // namespace ntoa
