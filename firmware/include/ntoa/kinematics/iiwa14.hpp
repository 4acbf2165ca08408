// ntoa/kinematics/iiwa14.hpp - KUKA LBR iiwa 14 R820 from its public standard DH table (flange, no tool):
// a = 0, alpha = [-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0], d = [0.36, 0, 0.42, 0, 0.40, 0, 0.126] m,
// range +-[170, 120, 170, 120, 170, 120, 175] deg. Other twists and lengths than the PA10: it shows the
// chain code is generic.
#pragma once

#include "ntoa/kinematics/dh_table.hpp"

namespace ntoa {

template <typename Scalar>
using Iiwa14Model = RobotModel<Scalar, 7, 4>;

template <typename Scalar>
Iiwa14Model<Scalar> iiwa14_model() {
  constexpr double h = 1.5707963267948966;  // pi / 2
  constexpr double deg = 3.14159265358979323846 / 180.0;
  const DhTable<7> table{{0, 0, 0, 0, 0, 0, 0},
                         {-h, h, h, -h, -h, h, 0},
                         {0.36, 0, 0.42, 0, 0.40, 0, 0.126},
                         {170, 120, 170, 120, 170, 120, 175},
                         {85 * deg, 85 * deg, 100 * deg, 75 * deg, 130 * deg, 135 * deg, 135 * deg}};
  const ZLink links[4] = {{0, 0.36}, {2, 0.42}, {4, 0.40}, {6, 0.126}};
  return model_from_dh_table<Scalar>(table, links);
}

}  // namespace ntoa
