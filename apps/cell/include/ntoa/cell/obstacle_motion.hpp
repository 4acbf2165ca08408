// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/obstacle_motion.hpp - how an obstacle of a scenario moves: still, at a constant
// velocity ("motion": {"type": "linear", "velocity_mps": [...]}) or through timed waypoints of its first
// point ("motion": {"type": "waypoints", "points": [[t, x, y, z], ...]}: straight lines between them, at
// rest before the first and after the last). The shape moves rigidly; the obstacle at a time carries the
// velocity it has then (Obstacle::velocity_mps), which the damper's rate term takes.
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "ntoa/geometry/obstacle.hpp"

namespace ntoa::cell {

struct ObstacleMotion {
  enum class Kind { still, linear, waypoints };
  Kind kind = Kind::still;
  Vector3<double> velocity_mps = Vector3<double>::Zero();  // linear
  std::vector<std::array<double, 4>> points;               // waypoints: t (s, increasing), x, y, z (m)

  bool moves() const { return kind != Kind::still; }
  // The fastest it moves (the damper margin's w: clearance_margin.hpp).
  double max_speed_mps() const {
    double w = kind == Kind::linear ? velocity_mps.norm() : 0.0;
    for (std::size_t i = 0; kind == Kind::waypoints && i + 1 < points.size(); ++i) {
      w = std::max(w, (point(points[i + 1]) - point(points[i])).norm() / (points[i + 1][0] - points[i][0]));
    }
    return w;
  }

  // The obstacle at time t, from its shape at t = 0 (`shape0`, whose first point is where it starts).
  Obstacle<double> at(const Obstacle<double>& shape0, double t_s) const {
    if (kind == Kind::linear) return shape0.translated(t_s * velocity_mps).moving_at(velocity_mps);
    if (kind == Kind::still) return shape0;
    Vector3<double> p = point(points.front()), v = Vector3<double>::Zero();
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const auto& a = points[i];
      const auto& b = points[i + 1];
      if (t_s >= b[0]) {
        p = point(b);
        continue;
      }
      if (t_s < a[0]) break;
      v = (point(b) - point(a)) / (b[0] - a[0]);
      p = point(a) + (t_s - a[0]) * v;
      break;
    }
    return shape0.translated(p - shape0.edges[0].a_m).moving_at(v);
  }

 private:
  static Vector3<double> point(const std::array<double, 4>& w) { return {w[1], w[2], w[3]}; }
};

}  // namespace ntoa::cell
