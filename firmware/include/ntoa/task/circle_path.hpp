// SPDX-License-Identifier: Apache-2.0
// ntoa/task/circle_path.hpp - the desired end-effector path of the paper's section 4: a circle of radius
// rho traversed `turns` times (once in the paper) in T seconds, in a plane tilted by `tilt` about the x axis,
// starting at r0 with the smooth phase phi(t) = 2 pi turns sin^2(pi t / (2 T)) (zero speed at both ends).
// Gives r_d and r_d_dot of eq. (6): the task a controller follows when no planner sends setpoints
// (the reproduction, the vcan suite). Evaluated in double (std::sin, std::cos), like discrete_gains.hpp.
#pragma once

#include <cmath>

#include "ntoa/scalar/types.hpp"

namespace ntoa {

struct CirclePath {
  Vector3<double> start_m;
  double radius_m = 0.2;
  double duration_s = 10.0;
  double tilt_rad = 3.14159265358979323846 / 6.0;
  double turns = 1.0;

  double phase(double t_s) const {
    const double s = std::sin(kPi * t_s / (2.0 * duration_s));
    return 2.0 * kPi * turns * s * s;
  }
  double phase_rate(double t_s) const { return turns * kPi * kPi / duration_s * std::sin(kPi * t_s / duration_s); }

  Vector3<double> position_m(double t_s) const {
    const double phi = phase(t_s);
    return start_m + radius_m * Vector3<double>(std::cos(phi) - 1.0, std::sin(phi) * std::cos(tilt_rad),
                                                std::sin(phi) * std::sin(tilt_rad));
  }
  Vector3<double> velocity_mps(double t_s) const {
    const double phi = phase(t_s);
    return radius_m * phase_rate(t_s) *
           Vector3<double>(-std::sin(phi), std::cos(phi) * std::cos(tilt_rad), std::cos(phi) * std::sin(tilt_rad));
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
};

}  // namespace ntoa
