// ntoa/kinematics/pa10.hpp - the Mitsubishi PA10-7C of the paper's section 4, with its long tool.
// Standard DH: a = 0, alpha = [-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0],
// d = [0.317, 0, 0.45, 0, 0.48, 0, 0.07 + tool] m, joint range +-[177, 94, 174, 137, 255, 165, 255] deg.
// Links for obstacle distances: base-shoulder, shoulder-elbow, elbow-wrist, wrist-tool tip.
#pragma once

#include "ntoa/kinematics/dh_table.hpp"

namespace ntoa {

constexpr int kPa10Joints = 7;
constexpr int kPa10Links = 4;
constexpr double kPa10DefaultToolLength_m = 0.20;

template <typename Scalar>
using Pa10Model = RobotModel<Scalar, kPa10Joints, kPa10Links>;

template <typename Scalar>
Pa10Model<Scalar> pa10_model(double tool_length_m = kPa10DefaultToolLength_m) {
  constexpr double h = 1.5707963267948966;  // pi / 2
  constexpr double two_pi = 6.283185307179586;
  constexpr double flange_d_m = 0.07;
  // Nominal PA10-7C joint speeds: shoulder 57 deg/s, upper arm and elbow 114 deg/s, wrist 360 deg/s.
  const DhTable<kPa10Joints> table{{0, 0, 0, 0, 0, 0, 0},
                                   {-h, h, -h, h, -h, h, 0},
                                   {0.317, 0, 0.45, 0, 0.48, 0, flange_d_m},
                                   {177, 94, 174, 137, 255, 165, 255},
                                   {1.0, 1.0, 2.0, 2.0, two_pi, two_pi, two_pi}};
  // Frame 2 sits at the shoulder, frame 4 at the elbow, frame 6 at the wrist.
  const ZLink links[kPa10Links] = {{0, 0.317}, {2, 0.45}, {4, 0.48}, {6, flange_d_m}};
  Pa10Model<Scalar> model = model_from_dh_table<Scalar>(table, links);
  // The tool lengthens the last DH offset and the last link; added in Scalar (no double arithmetic at
  // run time in a fixed-point image).
  const Scalar tool_m = lit<Scalar>(tool_length_m);
  model.dh[kPa10Joints - 1].d_m += tool_m;
  model.links[kPa10Links - 1].to_local_m.z() += tool_m;
  return model;
}

}  // namespace ntoa
