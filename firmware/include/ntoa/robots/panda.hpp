// SPDX-License-Identifier: Apache-2.0
// ntoa/robots/panda.hpp - Franka Emika Panda from its published modified (Craig) DH table, to the flange:
// a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088] m, d = [0.333, 0, 0.316, 0, 0.384, 0, 0] m,
// alpha = [0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2], flange d = 0.107 m (the tool transform).
// Limits from the data sheet: position (q4 and q6 asymmetric), velocity and acceleration.
#pragma once

#include "ntoa/kinematics/robot_spec.hpp"

namespace ntoa {

constexpr int kPandaJoints = 7;
constexpr int kPandaLinks = 6;

inline constexpr RobotSpec<kPandaJoints, kPandaLinks> kPandaSpec{
    DhConvention::modified,
    {{{0, 0, 0.333, 0, -2.8973, 2.8973, 2.1750, 15.0},
      {0, -detail::kPi / 2, 0, 0, -1.7628, 1.7628, 2.1750, 7.5},
      {0, detail::kPi / 2, 0.316, 0, -2.8973, 2.8973, 2.1750, 10.0},
      {0.0825, detail::kPi / 2, 0, 0, -3.0718, -0.0698, 2.1750, 12.5},
      {-0.0825, -detail::kPi / 2, 0.384, 0, -2.8973, 2.8973, 2.6100, 15.0},
      {0, detail::kPi / 2, 0, 0, -0.0175, 3.7525, 2.6100, 20.0},
      {0.088, detail::kPi / 2, 0, 0, -2.8973, 2.8973, 2.6100, 20.0}}},
    {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0.107}},
    // Centre lines between the frame origins that differ: base column, upper arm, the two elbow offsets,
    // the wrist offset and the flange (frames 1 and 2, 5 and 6 coincide).
    {{frame_link(0, 1), frame_link(2, 3), frame_link(3, 4), frame_link(4, 5), frame_link(6, 7), frame_link(7, 8)}}};

template <typename Scalar>
using PandaModel = ModelOf<Scalar, kPandaSpec>;

template <typename Scalar>
PandaModel<Scalar> panda_model() {
  return model_of<Scalar, kPandaSpec>();
}

}  // namespace ntoa
