// SPDX-License-Identifier: Apache-2.0
// ntoa/robots/pa10.hpp - the Mitsubishi PA10-7C of the paper's section 4, with its long tool.
// Standard DH: a = 0, alpha = [-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0],
// d = [0.317, 0, 0.45, 0, 0.48, 0, 0.07 + tool] m, joint range +-[177, 94, 174, 137, 255, 165, 255] deg.
// Links for obstacle distances: base-shoulder, shoulder-elbow, elbow-wrist, wrist-tool tip.
#pragma once

#include "ntoa/kinematics/robot_spec.hpp"

namespace ntoa {

constexpr int kPa10Joints = 7;
constexpr int kPa10Links = 4;
constexpr double kPa10DefaultToolLength_m = 0.20;
constexpr double kPa10FlangeD_m = 0.07;

// The arm to its flange. Nominal PA10-7C joint speeds: shoulder 57 deg/s, upper arm and elbow 114 deg/s,
// wrist 360 deg/s. The data sheet gives no acceleration limits: 5 rad/s^2 is assumed for every joint.
inline constexpr RobotSpec<kPa10Joints, kPa10Links> kPa10Spec{
    DhConvention::standard,
    {{{0, -detail::kPi / 2, 0.317, 0, -degrees(177), degrees(177), 1.0, 5.0},
      {0, detail::kPi / 2, 0, 0, -degrees(94), degrees(94), 1.0, 5.0},
      {0, -detail::kPi / 2, 0.45, 0, -degrees(174), degrees(174), 2.0, 5.0},
      {0, detail::kPi / 2, 0, 0, -degrees(137), degrees(137), 2.0, 5.0},
      {0, -detail::kPi / 2, 0.48, 0, -degrees(255), degrees(255), 2 * detail::kPi, 5.0},
      {0, detail::kPi / 2, 0, 0, -degrees(165), degrees(165), 2 * detail::kPi, 5.0},
      {0, 0, kPa10FlangeD_m, 0, -degrees(255), degrees(255), 2 * detail::kPi, 5.0}}},
    {},
    // Frame 2 sits at the shoulder, frame 4 at the elbow, frame 6 at the wrist.
    {{z_link(0, 0.317), z_link(2, 0.45), z_link(4, 0.48), z_link(6, kPa10FlangeD_m)}}};

template <typename Scalar>
using Pa10Model = ModelOf<Scalar, kPa10Spec>;

template <typename Scalar>
Pa10Model<Scalar> pa10_model(double tool_length_m = kPa10DefaultToolLength_m) {
  Pa10Model<Scalar> model = model_of<Scalar, kPa10Spec>();
  // The tool lengthens the last DH offset and the last link (the paper's model of it); added in Scalar (no
  // double arithmetic at run time in a fixed-point image).
  const Scalar tool_m = lit<Scalar>(tool_length_m);
  model.dh[kPa10Joints - 1].d_m += tool_m;
  model.links[kPa10Links - 1].to_local_m.z() += tool_m;
  return model;
}

}  // namespace ntoa
