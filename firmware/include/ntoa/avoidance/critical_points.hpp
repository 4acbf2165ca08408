// ntoa/avoidance/critical_points.hpp - the critical points C_i of Lee & Buss (2007) as used in the
// paper's eq. (6): for each link and each obstacle, the point of the link closest to the obstacle and the
// distance d_ij between them. Links and obstacles may have radii (capsules, spheres): d_ij is then the
// distance between the surfaces, the centre-line distance minus both radii (negative when they overlap).
#pragma once

#include <array>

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
  std::array<CriticalPoint<Scalar>, static_cast<std::size_t>(Links * MaxObstacles)> points{};
  int count = 0;
  // Smallest d_ij and its index; min_distance_m is 1e9 m when there is no obstacle (representable in
  // every scalar type, Q31.32 included).
  int nearest = -1;

  Scalar min_distance_m() const { return nearest < 0 ? no_obstacle_distance() : points[static_cast<std::size_t>(nearest)].distance_m; }
  static constexpr Scalar no_obstacle_distance() { return lit<Scalar>(1.0e9); }
};

template <typename Scalar, int Joints>
Segment<Scalar> link_segment_in_world(const ChainPose<Scalar, Joints>& pose, const LinkSegment<Scalar>& link) {
  return {pose.to_world(link.body, link.from_local_m), pose.to_world(link.body, link.to_local_m)};
}

template <typename Scalar, int Joints, int Links, int MaxObstacles>
void find_critical_points(const RobotModel<Scalar, Joints, Links>& model, const ChainPose<Scalar, Joints>& pose,
                          const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                          CriticalPointSet<Scalar, Links, MaxObstacles>& out) {
  out.count = 0;
  out.nearest = -1;
  for (int l = 0; l < Links; ++l) {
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
