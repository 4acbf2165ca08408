// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/clearance_margin.hpp - what the damper mode (clearance_constraint.hpp) guarantees at a
// control period h, derived in docs/math.md ("The discrete-time margin"). With e = d - d_s, k = xi / (d_i' -
// d_s) and a command qd held for one period, each period gives
//   e_{n+1} >= (1 - h k) e_n - c,    c = h^2 B / 2 + h nu,
// where B = R S^2 + 2 S w bounds how fast the distance's rate can change under the held command (S = sum_j
// |qd_j|, R = 3 reach + 2 (d_i' + obstacle radius): the obstacle point seen from a link turns about the
// joint axes; w the speed of an obstacle moving at constant velocity, seen from a link that turns at up to
// S) and nu is the rate at which an unmodelled joint velocity (the noise of eq. 7 at the joints) changes d.
// For h k <= 1 and e_0 >= 0,
//   e_n >= -c / (h k)  at the samples,   and  >= -(c / (h k) + c)  between them:
// the margin. Proven for point and sphere obstacles and links within one body (the distance to a convex
// set is convex in the obstacle's position seen from the link); for segments and windows the same figure
// is checked by experiment. Host-side analysis in double: the firmware never needs it at run time.
#pragma once

#include <algorithm>
#include <cmath>

#include "ntoa/avoidance/velocity_damper.hpp"

namespace ntoa {

// The distance from the base to the tool tip can never exceed the sum of the joint-to-joint offsets:
// sum_j sqrt(a_j^2 + d_j^2) plus the tool's offset and the largest link radius (a bound on every link
// surface's distance from the first joint's axis).
template <typename Model>
double arm_reach_m(const Model& model) {
  double reach = 0, radius = 0;
  for (const auto& j : model.dh) reach += std::hypot(to_double(j.a_m), to_double(j.d_m));
  reach += std::sqrt(to_double(model.tool.position_m.squaredNorm()));
  for (int l = 0; l < model.link_count(); ++l)
    radius = std::max(radius, to_double(model.links[static_cast<std::size_t>(l)].radius_m));
  return reach + radius;
}

// R of the header for `model`, the damper `p` and obstacles of radius up to `obstacle_radius_m`.
template <typename Model>
double turning_radius_m(const Model& model, const DamperParams<double>& p, double obstacle_radius_m = 0) {
  return 3 * arm_reach_m(model) + 2 * (p.influence_m + obstacle_radius_m);
}

// S at the joint velocity limits: the a-priori bound.
template <typename Model>
double joint_speed_sum_limit_radps(const Model& model) {
  double s = 0;
  for (int j = 0; j < Model::kJoints; ++j) s += to_double(model.joint_velocity_max_radps(j));
  return s;
}

struct ClearanceMargin {
  double curvature_mps2 = 0;  // B
  double per_period_m = 0;    // c
  double margin_m = 0;        // c / (h k) + c: d >= d_s - margin_m at every instant
  bool valid = false;         // h k <= 1 (beyond it the recursion may overshoot: no margin is claimed)
};

// The margin at period h for a turning radius R (turning_radius_m), joint speeds summing to at most
// `speed_sum_radps` (joint_speed_sum_limit_radps, or a run's largest), an unmodelled distance rate of at
// most `noise_rate_mps` and obstacles moving at constant velocities of at most `obstacle_speed_mps`.
inline ClearanceMargin clearance_margin(const DamperParams<double>& p, double period_s, double turning_radius_m,
                                        double speed_sum_radps, double noise_rate_mps = 0,
                                        double obstacle_speed_mps = 0) {
  ClearanceMargin m;
  const double k = p.gain_xi / (p.influence_m - p.safe_m);
  m.curvature_mps2 = speed_sum_radps * (turning_radius_m * speed_sum_radps + 2 * obstacle_speed_mps);
  m.per_period_m = 0.5 * period_s * period_s * m.curvature_mps2 + period_s * noise_rate_mps;
  m.valid = period_s > 0 && period_s * k <= 1.0;
  m.margin_m = m.per_period_m / (period_s * k) + m.per_period_m;
  return m;
}

}  // namespace ntoa
