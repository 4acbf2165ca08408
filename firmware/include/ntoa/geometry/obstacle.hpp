// SPDX-License-Identifier: Apache-2.0
// ntoa/geometry/obstacle.hpp - the obstacle shapes of the paper's section 4: a point (4.1), a segment,
// and a window-shaped obstacle (4.2): a rectangular frame of four edges through which the arm reaches;
// and their swept-sphere forms: a sphere (a point with a radius) and a capsule (a segment with a radius).
// Any shape may have a radius: its distances are to the surface, the centre-line distance minus the
// radius. An obstacle may move: its velocity is a rigid translation (the damper's rate term:
// velocity_damper.hpp; the escape of the paper does not read it). ObstacleSet holds a fixed number of them;
// its capacity is part of the type (no heap).
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/geometry/closest_points.hpp"

namespace ntoa {

enum class ObstacleKind : std::uint8_t { point, segment, window, sphere, capsule, count };

inline constexpr EnumNames<ObstacleKind> kObstacleKindNames{{"point", "segment", "window", "sphere", "capsule"}};
static_assert(names_complete(kObstacleKindNames), "every ObstacleKind has a name");
constexpr const char* to_string(ObstacleKind k) { return enum_name(k, kObstacleKindNames); }

// The number of edges a shape has (a point or a sphere: one edge of zero length).
constexpr int edge_count_of(ObstacleKind k) { return k == ObstacleKind::window ? 4 : 1; }

template <typename Scalar>
struct Obstacle {
  static constexpr int kMaxEdges = 4;

  // (kind and edge_count share the first 8 bytes: no padding after a narrow member but there, RAM on the M3)
  ObstacleKind kind = ObstacleKind::point;
  int edge_count = 0;
  std::array<Segment<Scalar>, kMaxEdges> edges{};          // a point is one zero-length edge
  Scalar radius_m{};                                       // 0 for the paper's shapes
  Vector3<Scalar> velocity_mps = Vector3<Scalar>::Zero();  // of every point of the obstacle; zero: it stands still

  static Obstacle point(const Vector3<Scalar>& p_m) { return of(ObstacleKind::point, {{{p_m, p_m}}}, 1); }
  static Obstacle segment(const Vector3<Scalar>& a_m, const Vector3<Scalar>& b_m) {
    return of(ObstacleKind::segment, {{{a_m, b_m}}}, 1);
  }
  static Obstacle sphere(const Vector3<Scalar>& centre_m, Scalar radius_m) {
    return of(ObstacleKind::sphere, {{{centre_m, centre_m}}}, 1, radius_m);
  }
  static Obstacle capsule(const Vector3<Scalar>& a_m, const Vector3<Scalar>& b_m, Scalar radius_m) {
    return of(ObstacleKind::capsule, {{{a_m, b_m}}}, 1, radius_m);
  }
  // This obstacle moving at v_mps.
  Obstacle moving_at(const Vector3<Scalar>& v_mps) const {
    Obstacle out = *this;
    out.velocity_mps = v_mps;
    return out;
  }
  // This obstacle displaced by offset_m (its velocity kept): where it is after t at its velocity, offset = v t.
  Obstacle translated(const Vector3<Scalar>& offset_m) const {
    Obstacle out = *this;
    for (int e = 0; e < edge_count; ++e) {
      auto& edge = out.edges[static_cast<std::size_t>(e)];
      edge = {edge.a_m + offset_m, edge.b_m + offset_m};
    }
    return out;
  }
  bool is_point_like() const { return kind == ObstacleKind::point || kind == ObstacleKind::sphere; }
  bool is_moving() const {
    return velocity_mps(0) != Scalar(0) || velocity_mps(1) != Scalar(0) || velocity_mps(2) != Scalar(0);
  }
  // The frame through the corners c0 -> c1 -> c2 -> c3 -> c0.
  static Obstacle window(const Vector3<Scalar>& c0, const Vector3<Scalar>& c1, const Vector3<Scalar>& c2,
                         const Vector3<Scalar>& c3) {
    return of(ObstacleKind::window, {{{c0, c1}, {c1, c2}, {c2, c3}, {c3, c0}}}, 4);
  }
  // An axis-aligned window frame in the horizontal plane z = z_m.
  static Obstacle window_in_plane_z(Scalar z_m, Scalar x_min_m, Scalar x_max_m, Scalar y_min_m, Scalar y_max_m) {
    return window({x_min_m, y_min_m, z_m}, {x_max_m, y_min_m, z_m}, {x_max_m, y_max_m, z_m}, {x_min_m, y_max_m, z_m});
  }

  template <typename Other>
  Obstacle<Other> cast() const {
    Obstacle<Other> out;
    out.kind = kind;
    out.edge_count = edge_count;
    out.radius_m = scalar_cast<Other>(radius_m);
    out.velocity_mps = scalar_cast<Other>(velocity_mps);
    for (std::size_t e = 0; e < edges.size(); ++e)
      out.edges[e] = {scalar_cast<Other>(edges[e].a_m), scalar_cast<Other>(edges[e].b_m)};
    return out;
  }

  // A known kind with its number of edges, finite coordinates and velocity, a point-like shape's edge of
  // zero length, and a finite radius >= 0.
  bool is_valid() const {
    if (static_cast<std::size_t>(kind) >= kObstacleKindNames.size() || edge_count != edge_count_of(kind)) return false;
    if (!is_finite_non_negative(radius_m) || !all_finite(velocity_mps)) return false;
    for (int e = 0; e < edge_count; ++e) {
      const auto& edge = edges[static_cast<std::size_t>(e)];
      if (!all_finite(edge.a_m) || !all_finite(edge.b_m)) return false;
    }
    return !is_point_like() || edges[0].a_m == edges[0].b_m;
  }

 private:
  static Obstacle of(ObstacleKind k, const std::array<Segment<Scalar>, kMaxEdges>& e, int count,
                     Scalar radius = Scalar(0)) {
    return {k, count, e, radius, Vector3<Scalar>::Zero()};
  }
};

template <typename Scalar>
using EdgeRays = std::array<SegmentRay<Scalar>, Obstacle<Scalar>::kMaxEdges>;

template <typename Scalar>
EdgeRays<Scalar> edge_rays(const Obstacle<Scalar>& obstacle) {
  EdgeRays<Scalar> rays{};
  for (int e = 0; e < obstacle.edge_count; ++e)
    rays[static_cast<std::size_t>(e)] = ray_of(obstacle.edges[static_cast<std::size_t>(e)]);
  return rays;
}

// Closest points between a link segment and an obstacle: the nearest of the obstacle's edges, given the
// edges in ray form. Edges are tried nearest box first; an edge whose box gap is not below the best squared
// distance so far cannot be nearer and is skipped (on a window most of the four are).
template <typename Scalar>
ClosestPoints<Scalar> closest_to_obstacle(const Segment<Scalar>& link, const Obstacle<Scalar>& obstacle,
                                          const EdgeRays<Scalar>& rays) {
  const SegmentRay<Scalar> link_ray = ray_of(link);
  if (obstacle.is_point_like()) return with_distance(nearest_to_point(link_ray, obstacle.edges[0].a_m));
  std::array<Scalar, Obstacle<Scalar>::kMaxEdges> gap_sq{};
  std::size_t first = 0;
  for (std::size_t e = 0; e < static_cast<std::size_t>(obstacle.edge_count); ++e) {
    gap_sq[e] = box_gap_sq(link_ray, rays[e]);
    if (gap_sq[e] < gap_sq[first]) first = e;
  }
  NearestPair<Scalar> best = nearest_between(link_ray, rays[first]);
  for (std::size_t e = 0; e < static_cast<std::size_t>(obstacle.edge_count); ++e) {
    if (e == first || !(gap_sq[e] < best.distance_sq)) continue;
    const NearestPair<Scalar> c = nearest_between(link_ray, rays[e]);
    if (c.distance_sq < best.distance_sq) best = c;
  }
  return with_distance(best);
}

template <typename Scalar>
ClosestPoints<Scalar> closest_to_obstacle(const Segment<Scalar>& link, const Obstacle<Scalar>& obstacle) {
  return closest_to_obstacle(link, obstacle, edge_rays(obstacle));
}

template <typename Scalar, int Capacity>
class ObstacleSet {
  static_assert(Capacity >= 0, "capacity must not be negative");

 public:
  static constexpr int kCapacity = Capacity;

  // False (and nothing stored) when the set is full or the obstacle is malformed.
  bool add(const Obstacle<Scalar>& obstacle) {
    if (count_ >= Capacity || !obstacle.is_valid()) return false;
    rays_[static_cast<std::size_t>(count_)] = edge_rays(obstacle);
    moving_[static_cast<std::size_t>(count_)] = obstacle.is_moving();
    items_[static_cast<std::size_t>(count_++)] = obstacle;
    return true;
  }
  // False (and nothing changed) when i is not an obstacle of the set or the obstacle is malformed.
  bool replace(int i, const Obstacle<Scalar>& obstacle) {
    if (i < 0 || i >= count_ || !obstacle.is_valid()) return false;
    rays_[static_cast<std::size_t>(i)] = edge_rays(obstacle);
    moving_[static_cast<std::size_t>(i)] = obstacle.is_moving();
    items_[static_cast<std::size_t>(i)] = obstacle;
    return true;
  }
  void clear() { count_ = 0; }
  int size() const { return count_; }
  const Obstacle<Scalar>& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }
  // The edges of obstacle i in ray form, derived once when it was added.
  const EdgeRays<Scalar>& rays(int i) const { return rays_[static_cast<std::size_t>(i)]; }
  // Whether obstacle i has a velocity, decided once when it was added (a flag the step reads per row).
  bool is_moving(int i) const { return moving_[static_cast<std::size_t>(i)]; }

 private:
  std::array<Obstacle<Scalar>, Capacity> items_{};
  std::array<EdgeRays<Scalar>, Capacity> rays_{};
  int count_ = 0;
  std::array<bool, Capacity> moving_{};  // (after count_: in its padding for up to 4 obstacles)
};

}  // namespace ntoa
