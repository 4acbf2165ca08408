// SPDX-License-Identifier: Apache-2.0
// clearance_window.hpp - the window the damper mode is tested and benchmarked on: a frame in the plane
// z = 1.12 m, x in [-0.40, 0.10] m, y in [-0.22, 0.15] m, which the PA10's circle passes within the damper's
// influence distance and the paper's escape comes below the safety distance at kP = kI = 1e3.
#pragma once

#include "ntoa/geometry/obstacle.hpp"

namespace ntoa::test {

inline Obstacle<double> clearance_window() {
  return Obstacle<double>::window_in_plane_z(1.12, -0.40, 0.10, -0.22, 0.15);
}

}  // namespace ntoa::test
