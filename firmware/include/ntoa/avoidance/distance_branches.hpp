// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/distance_branches.hpp - the pairs of points whose distances make up a link's distance to an
// obstacle, for the damper mode's rows (velocity_damper.hpp). The distance between a link segment L
// and an edge E of an obstacle is the least of five branches: the pair nearest_between finds, and the
// distances from each end of L to E and from each end of E to L (each the distance from a point to a
// segment, a convex set). On a window it is the least of those over the four edges. Where two branches are
// nearly equal (a link nearly parallel to an edge, a link across a corner) the nearest pair jumps between
// them from step to step; a row on the nearest pair alone then holds the rate of one branch while the other
// approaches unheld, and the distance zigzags down through d_s. A row per branch holds each of them.
// DistanceBranches keeps the Capacity nearest branches inside the influence distance (nearest first, a pair
// already kept not twice) and counts those it had no room for.
#pragma once

#include <array>

#include "ntoa/avoidance/critical_points.hpp"

namespace ntoa {

template <typename Scalar, int Capacity>
class DistanceBranches {
  static_assert(Capacity >= 1, "room for one branch");

 public:
  void clear() {
    count_ = 0;
    dropped_ = 0;
  }
  int size() const { return count_; }
  // Offers inside the influence distance that found no room, or whose room a nearer one took (the farthest;
  // a pair offered again after it was dropped counts again: a count of offers, read as "any dropped").
  int dropped() const { return dropped_; }
  const CriticalPoint<Scalar>& operator[](int i) const { return points_[static_cast<std::size_t>(i)]; }

  // Keeps `p` in distance order unless the same pair of points (to 10 um) is kept already; when full, the
  // farthest of the kept ones and p is dropped.
  void offer(const CriticalPoint<Scalar>& p) {
    if (!holds(p)) insert(p);
  }
  // Whether the pair of p's points (its link and obstacle, to 10 um; its distance is not read) is kept.
  bool holds(const CriticalPoint<Scalar>& p) const {
    for (int i = 0; i < count_; ++i) {
      if (same_pair(points_[static_cast<std::size_t>(i)], p)) return true;
    }
    return false;
  }
  // offer() for a p that holds() has found new.
  void insert(const CriticalPoint<Scalar>& p) {
    int at = count_;
    while (at > 0 && p.distance_m < points_[static_cast<std::size_t>(at - 1)].distance_m) --at;
    if (at == Capacity) {
      ++dropped_;
      return;
    }
    if (count_ == Capacity) {
      ++dropped_;
      --count_;
    }
    for (int i = count_; i > at; --i) points_[static_cast<std::size_t>(i)] = points_[static_cast<std::size_t>(i - 1)];
    points_[static_cast<std::size_t>(at)] = p;
    ++count_;
  }

 private:
  static bool same_pair(const CriticalPoint<Scalar>& a, const CriticalPoint<Scalar>& b) {
    const Scalar tolerance = lit<Scalar>(1e-5);
    return a.link == b.link && a.obstacle == b.obstacle &&
           (a.on_link_m - b.on_link_m).cwiseAbs().maxCoeff() < tolerance &&
           (a.on_obstacle_m - b.on_obstacle_m).cwiseAbs().maxCoeff() < tolerance;
  }

  std::array<CriticalPoint<Scalar>, static_cast<std::size_t>(Capacity)> points_{};
  int count_ = 0;
  int dropped_ = 0;
};

namespace detail {
// `cp` (link, obstacle, body and radii from the critical point it refines) at the pair (on the link, on the
// obstacle) whose squared distance is `axis_sq`, offered when inside the influence distance and off the
// obstacle's centre line. The squared distance (the nearest-point search's own) is tested first, and the
// list for the same pair: only a new pair inside pays for its square root.
template <typename Scalar, int Capacity>
void offer_branch(const CriticalPoint<Scalar>& cp, const Vector3<Scalar>& on_link_m,
                  const Vector3<Scalar>& on_obstacle_m, Scalar axis_sq, Scalar radii_m, Scalar influence_m,
                  DistanceBranches<Scalar, Capacity>& out) {
  const Scalar reach = influence_m + radii_m;
  if (!(axis_sq < reach * reach) || !(axis_sq > Scalar(0))) return;
  CriticalPoint<Scalar> branch = cp;
  branch.on_link_m = on_link_m;
  branch.on_obstacle_m = on_obstacle_m;
  if (out.holds(branch)) return;  // another branch's pair (a nearest pair at an end): no second root
  branch.axis_distance_m = math::sqrt(axis_sq);
  branch.distance_m = branch.axis_distance_m - radii_m;
  if (branch.distance_m < influence_m && branch.axis_distance_m > Scalar(0)) out.insert(branch);
}

// The five branches of the link's distance to one edge (the file's comment).
template <typename Scalar, int Capacity>
void offer_edge_branches(const CriticalPoint<Scalar>& cp, const Segment<Scalar>& link,
                         const SegmentRay<Scalar>& link_ray, const Segment<Scalar>& edge,
                         const SegmentRay<Scalar>& edge_ray, Scalar radii_m, Scalar influence_m,
                         DistanceBranches<Scalar, Capacity>& out) {
  const NearestPair<Scalar> between = nearest_between(link_ray, edge_ray);
  const Scalar reach = influence_m + radii_m;
  if (!(between.distance_sq < reach * reach)) return;  // the least of the five: none is inside
  offer_branch(cp, between.on_first_m, between.on_second_m, between.distance_sq, radii_m, influence_m, out);
  for (const Vector3<Scalar>* end : {&link.a_m, &link.b_m}) {
    const NearestPair<Scalar> to_edge = nearest_to_point(edge_ray, *end);  // (on the edge, the link's end)
    offer_branch(cp, *end, to_edge.on_first_m, to_edge.distance_sq, radii_m, influence_m, out);
  }
  for (const Vector3<Scalar>* end : {&edge.a_m, &edge.b_m}) {
    const NearestPair<Scalar> to_link = nearest_to_point(link_ray, *end);  // (on the link, the edge's end)
    offer_branch(cp, to_link.on_first_m, *end, to_link.distance_sq, radii_m, influence_m, out);
  }
}
}  // namespace detail

// The branches of every critical point inside the influence distance (find_critical_points' output): a
// point-like obstacle's distance is one branch (the critical point itself); an edge's five are offered for
// each edge whose box lies within reach of the link's.
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int MaxObstacles,
          int Capacity>
void collect_distance_branches(const RobotModel<Scalar, Joints, Links, Features>& model,
                               const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                               const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                               const CriticalPointSet<Scalar, Links, MaxObstacles>& critical, Scalar influence_m,
                               DistanceBranches<Scalar, Capacity>& out) {
  out.clear();
  for (int k = 0; k < critical.count; ++k) {
    const CriticalPoint<Scalar>& cp = critical.points[static_cast<std::size_t>(k)];
    if (!(cp.distance_m < influence_m)) continue;
    const Obstacle<Scalar>& obstacle = obstacles[cp.obstacle];
    const LinkSegment<Scalar>& link = model.links[static_cast<std::size_t>(cp.link)];
    const Scalar radii = link.radius_m + obstacle.radius_m;
    if (obstacle.is_point_like()) {  // the critical point is the one branch, its distances already computed
      if (cp.axis_distance_m > Scalar(0)) out.offer(cp);
      continue;
    }
    const Segment<Scalar> segment = link_segment_in_world(pose, link);
    const SegmentRay<Scalar> link_ray = ray_of(segment);
    const Scalar reach = influence_m + radii;
    for (int e = 0; e < obstacle.edge_count; ++e) {
      const SegmentRay<Scalar>& edge_ray = obstacles.rays(cp.obstacle)[static_cast<std::size_t>(e)];
      if (!(box_gap_sq(link_ray, edge_ray) < reach * reach)) continue;
      detail::offer_edge_branches(cp, segment, link_ray, obstacle.edges[static_cast<std::size_t>(e)], edge_ray, radii,
                                  influence_m, out);
    }
  }
}

}  // namespace ntoa
