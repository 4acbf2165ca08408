// SPDX-License-Identifier: Apache-2.0
// ntoa/task/paper_scenes.hpp - the built-in scenes of the paper's section 4 on the PA10: the initial
// joints theta(0) = [0, -pi/4, 0, pi/2, 0, -pi/4, 0], the circle through the initial tool tip, the
// point obstacle (4.1) and the window-shaped obstacle (4.2), and the escape parameters.
#pragma once

#include "ntoa/control/scheme_params.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/task/circle_path.hpp"

namespace ntoa {

inline Vector<double, 7> paper_initial_joints() {
  constexpr double pi = 3.14159265358979323846;
  Vector<double, 7> q;
  q << 0, -pi / 4, 0, pi / 2, 0, -pi / 4, 0;
  return q;
}

// Placed so that MVN passes closer than 0.05 m and the avoidance schemes stay clear (docs/reproduction.md).
inline Obstacle<double> paper_point_obstacle() { return Obstacle<double>::point({-0.29, -0.06, 0.72}); }
inline Obstacle<double> paper_window_obstacle() {
  return Obstacle<double>::window_in_plane_z(1.15, -0.45, 0.14, -0.25, 0.17);
}

// kappa = 1 with d1 = 0.20 m, d2 = 0.05 m, v0 = 2 m/s.
inline EscapeProfile<double> paper_escape_profile() { return EscapeProfile<double>::paper(); }
constexpr double kPaperKappa = 1.0;
constexpr double kSafetyDistance_m = 0.05;

inline CirclePath paper_circle(const Vector<double, 7>& theta0 = paper_initial_joints()) {
  ChainPose<double, 7> pose;
  forward_kinematics(pa10_model<double>(), theta0, pose);
  CirclePath path;
  path.start_m = pose.end_effector_m();
  return path;
}

}  // namespace ntoa
