// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/critical_points.hpp - the critical points C_i of Lee & Buss (2007) as used in the
// paper's eq. (6): for each link and each obstacle, the point of the link closest to the obstacle and the
// distance d_ij between them. Links and obstacles may have radii (capsules, spheres): d_ij is then the
// distance between the surfaces, the centre-line distance minus both radii (negative when they overlap).
#pragma once

#include <array>
#include <limits>

#include "ntoa/geometry/obstacle.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"

namespace ntoa {

template <typename Scalar>
struct CriticalPoint {
  int link = 0;
  int obstacle = 0;
  int body = 0;                   // the body the link belongs to: joints 1..body move C_i
  Vector3<Scalar> on_link_m;      // C_i
  Vector3<Scalar> on_obstacle_m;  // nearest point of obstacle j
  Scalar distance_m{};            // d_ij, surface to surface
  Scalar axis_distance_m{};       // |C_i - nearest point|: centre line to centre line (the escape's direction)
};

template <typename Scalar, int Links, int MaxObstacles>
struct CriticalPointSet {
  std::array<CriticalPoint<Scalar>, static_cast<std::size_t>(Links* MaxObstacles)> points{};
  int count = 0;
  // Smallest d_ij and its index (-1: no obstacle). Without an obstacle min_distance_m is +infinity, or in
  // fixed point the largest value (Q31.32 has no infinity; nothing computes with it, it is only reported).
  int nearest = -1;

  Scalar min_distance_m() const {
    return nearest < 0 ? no_obstacle_distance() : points[static_cast<std::size_t>(nearest)].distance_m;
  }
  static Scalar no_obstacle_distance() {
    if constexpr (ScalarTraits<Scalar>::kHasExponent)
      return std::numeric_limits<Scalar>::infinity();
    else
      return Scalar::max();
  }
};

template <typename Scalar, int Joints, unsigned PoseFeatures>
Segment<Scalar> link_segment_in_world(const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                                      const LinkSegment<Scalar>& link) {
  return {pose.to_world(link.body, link.from_local_m), pose.to_world(link.end_body(), link.to_local_m)};
}

// out += J_Ci^T v for critical point `cp`: the point's Jacobian when its link lies in one body; for a link
// between two bodies, the blend (1 - u) J_from + u J_to of its ends' Jacobians at the point's parameter u
// along the link (the distance's rate at the nearest point, whose own motion along the link does not change it).
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures>
void add_critical_point_jacobian_transpose_times(const RobotModel<Scalar, Joints, Links, Features>& model,
                                                 const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                                                 const CriticalPoint<Scalar>& cp, const Vector3<Scalar>& v,
                                                 Vector<Scalar, Joints>& out) {
  const LinkSegment<Scalar>& link = model.links[static_cast<std::size_t>(cp.link)];
  if (!robot_feature::has(Features, robot_feature::kTwoBodyLinks) || !link.spans_two_bodies()) {
    add_point_jacobian_transpose_times(pose, cp.body, cp.on_link_m, v, out);
    return;
  }
  const Segment<Scalar> segment = link_segment_in_world(pose, link);
  const Vector3<Scalar> d = segment.b_m - segment.a_m;
  const Scalar length_sq = d.squaredNorm();
  Scalar u = length_sq > Scalar(0) ? (cp.on_link_m - segment.a_m).dot(d) / length_sq : Scalar(0);
  if (u < Scalar(0)) u = Scalar(0);
  if (u > Scalar(1)) u = Scalar(1);
  add_point_jacobian_transpose_times(pose, link.body, segment.a_m, Vector3<Scalar>((Scalar(1) - u) * v), out);
  add_point_jacobian_transpose_times(pose, link.end_body(), segment.b_m, Vector3<Scalar>(u * v), out);
}

template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures>
Vector<Scalar, Joints> critical_point_jacobian_transpose_times(const RobotModel<Scalar, Joints, Links, Features>& model,
                                                               const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                                                               const CriticalPoint<Scalar>& cp,
                                                               const Vector3<Scalar>& v) {
  Vector<Scalar, Joints> out = Vector<Scalar, Joints>::Zero();
  add_critical_point_jacobian_transpose_times(model, pose, cp, v, out);
  return out;
}

template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int MaxObstacles>
void find_critical_points(const RobotModel<Scalar, Joints, Links, Features>& model,
                          const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                          const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                          CriticalPointSet<Scalar, Links, MaxObstacles>& out) {
  out.count = 0;
  out.nearest = -1;
  for (int l = 0; l < model.link_count(); ++l) {
    const LinkSegment<Scalar>& link = model.links[static_cast<std::size_t>(l)];
    const Segment<Scalar> segment = link_segment_in_world(pose, link);
    for (int o = 0; o < obstacles.size(); ++o) {
      const ClosestPoints<Scalar> c = closest_to_obstacle(segment, obstacles[o], obstacles.rays(o));
      CriticalPoint<Scalar>& cp = out.points[static_cast<std::size_t>(out.count)];
      cp.link = l;
      cp.obstacle = o;
      cp.body = link.body;
      cp.on_link_m = c.on_first_m;
      cp.on_obstacle_m = c.on_second_m;
      cp.axis_distance_m = c.distance_m;
      cp.distance_m = c.distance_m - (link.radius_m + obstacles[o].radius_m);
      if (out.nearest < 0 || cp.distance_m < out.points[static_cast<std::size_t>(out.nearest)].distance_m) {
        out.nearest = out.count;
      }
      ++out.count;
    }
  }
}

}  // namespace ntoa
