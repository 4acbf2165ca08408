// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/escape_velocity.hpp - the escape velocity of Lee & Buss (2007) that replaces grad H in the
// paper's eq. (6): qd_C = sum_i J_Ci^T(theta) v_Cij, with the speed |v_Cij| following the paper's cosine
// profile between the inner threshold d2 and the outer threshold d1, capped at v0.
//
// Direction: v_Cij points from the obstacle to the critical point, i.e. AWAY from the obstacle. The paper's
// sentence reads "unit vector from the critical point to the obstacle", which taken literally would pull
// the link into the obstacle; the escape role of the term fixes the sign (docs/math.md).
#pragma once

#include "ntoa/avoidance/critical_points.hpp"

namespace ntoa {

template <typename Scalar>
struct EscapeProfile {
  Scalar outer_m{};        // d1: no escape beyond it
  Scalar inner_m{};        // d2: full speed v0 at and inside it
  Scalar max_speed_mps{};  // v0

  // The paper's section 4: d1 = 0.20 m, d2 = 0.05 m, v0 = 2 m/s.
  static EscapeProfile paper() {
    return EscapeProfile{}
        .with_outer_m(lit<Scalar>(0.20))
        .with_inner_m(lit<Scalar>(0.05))
        .with_max_speed_mps(Scalar(2));
  }
  // Named fields for a profile of one's own: EscapeProfile<double>{}.with_outer_m(0.3).with_inner_m(0.1)...
  EscapeProfile with_outer_m(Scalar d1) const { return {d1, inner_m, max_speed_mps}; }
  EscapeProfile with_inner_m(Scalar d2) const { return {outer_m, d2, max_speed_mps}; }
  EscapeProfile with_max_speed_mps(Scalar v0) const { return {outer_m, inner_m, v0}; }

  bool is_valid() const {
    return math::is_finite(outer_m) && math::is_finite(inner_m) && math::is_finite(max_speed_mps) &&
           inner_m >= Scalar(0) && outer_m > inner_m && max_speed_mps >= Scalar(0);
  }
};

// |v_Cij| as a function of d_ij:
//   0                                               for d1 < d
//   v0 / 2 * (cos(pi * (d - d2) / (d1 - d2)) + 1)   for d2 < d <= d1
//   v0                                              for d <= d2
template <typename Scalar>
Scalar escape_speed(const EscapeProfile<Scalar>& p, Scalar distance_m) {
  if (distance_m > p.outer_m) return Scalar(0);
  if (distance_m <= p.inner_m) return p.max_speed_mps;
  const Scalar phase = math::pi<Scalar>() * (distance_m - p.inner_m) / (p.outer_m - p.inner_m);
  return p.max_speed_mps * lit<Scalar>(0.5) * (math::cos(phase) + Scalar(1));
}

template <typename Scalar, int Joints>
struct EscapeVelocity {
  Vector<Scalar, Joints> qd_radps = Vector<Scalar, Joints>::Zero();  // qd_C
  int active = 0;                                                    // critical points inside d1 that contributed
  bool contact =
      false;  // some centre-line distance is numerically zero: no direction exists, that pair contributes nothing
};

namespace detail {
// sqrt(x) for x > 0 at compile time (Newton from above; within an ulp of the rounded root).
constexpr double constant_sqrt(double x) {
  double y = x < 1.0 ? 1.0 : x;
  for (int i = 0; i < 200; ++i) {
    const double next = 0.5 * (y + x / y);
    if (!(next < y)) break;
    y = next;
  }
  return y;
}
}  // namespace detail

// Distances at or below this have no usable direction: sqrt(eps) (double ~1.5e-8 m, Q31.32 2^-16 m), a
// constant of the scalar type (no square root at run time).
template <typename Scalar>
Scalar contact_distance_m() {
  constexpr double kDistance = detail::constant_sqrt(to_double(math::epsilon<Scalar>()));
  return lit<Scalar>(kDistance);
}

template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int MaxObstacles>
EscapeVelocity<Scalar, Joints> escape_velocity(const RobotModel<Scalar, Joints, Links, Features>& model,
                                               const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                                               const CriticalPointSet<Scalar, Links, MaxObstacles>& critical,
                                               const EscapeProfile<Scalar>& profile) {
  EscapeVelocity<Scalar, Joints> out;
  for (int k = 0; k < critical.count; ++k) {
    const CriticalPoint<Scalar>& cp = critical.points[static_cast<std::size_t>(k)];
    const Scalar speed = escape_speed(profile, cp.distance_m);
    if (!(speed > Scalar(0))) continue;
    if (cp.axis_distance_m <= contact_distance_m<Scalar>()) {
      out.contact = true;
      continue;
    }
    // v_Cij = speed u_ij with u_ij = (C_i - obstacle point) / |C_i - obstacle point|, the unit vector away
    // from the obstacle (the speed follows the surface distance d_ij, the direction the centre lines).
    const Vector3<Scalar> v = (speed / cp.axis_distance_m) * (cp.on_link_m - cp.on_obstacle_m);
    add_critical_point_jacobian_transpose_times(model, pose, cp, v, out.qd_radps);
    ++out.active;
  }
  return out;
}

}  // namespace ntoa
