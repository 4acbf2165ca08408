// ntoa/geometry/closest_points.hpp - closest points between a point and a segment and between two
// segments, robust for parallel and zero-length segments. They give the critical point C_i and the
// minimum distance d_ij of the escape velocity (Lee & Buss 2007, used in the paper's eq. 6).
#pragma once

#include "ntoa/scalar/types.hpp"

namespace ntoa {

template <typename Scalar>
struct Segment {
  Vector3<Scalar> a_m;
  Vector3<Scalar> b_m;
};

template <typename Scalar>
struct ClosestPoints {
  Vector3<Scalar> on_first_m;   // on the first argument (the link)
  Vector3<Scalar> on_second_m;  // on the second argument (the obstacle)
  Scalar distance_m;
};

namespace detail {
template <typename Scalar>
Scalar clamp_unit(Scalar x) {
  if (x < Scalar(0)) return Scalar(0);
  if (x > Scalar(1)) return Scalar(1);
  return x;
}

// Squared lengths at or below this are treated as a point: lengths below eps times the problem's size,
// where the projection onto the segment carries no information any more.
template <typename Scalar>
Scalar degenerate_length_sq(Scalar scale_sq) {
  return math::epsilon<Scalar>() * math::epsilon<Scalar>() * scale_sq;
}

template <typename Scalar>
ClosestPoints<Scalar> make_closest(const Vector3<Scalar>& on_first, const Vector3<Scalar>& on_second) {
  return {on_first, on_second, (on_first - on_second).norm()};
}
}  // namespace detail

// Closest point of segment s to point p. A zero-length segment behaves as its point a.
template <typename Scalar>
ClosestPoints<Scalar> closest_segment_point(const Segment<Scalar>& s, const Vector3<Scalar>& p_m) {
  const Vector3<Scalar> dir = s.b_m - s.a_m;
  const Scalar len_sq = dir.squaredNorm();
  Scalar t(0);
  if (len_sq > detail::degenerate_length_sq(len_sq + (p_m - s.a_m).squaredNorm())) {
    t = detail::clamp_unit((p_m - s.a_m).dot(dir) / len_sq);
  }
  return detail::make_closest<Scalar>(s.a_m + t * dir, p_m);
}

// Closest points of segments s1 (parameter u in [0, 1]) and s2 (parameter w in [0, 1]).
// Parallel segments: u is first fixed at 0, w is clamped, then u is re-projected; this still yields a
// closest pair (the distance of parallel segments is attained at an end point of one of them).
template <typename Scalar>
ClosestPoints<Scalar> closest_segment_segment(const Segment<Scalar>& s1, const Segment<Scalar>& s2) {
  const Vector3<Scalar> d1 = s1.b_m - s1.a_m;
  const Vector3<Scalar> d2 = s2.b_m - s2.a_m;
  const Vector3<Scalar> r = s1.a_m - s2.a_m;
  const Scalar len1_sq = d1.squaredNorm();
  const Scalar len2_sq = d2.squaredNorm();
  const Scalar f = d2.dot(r);
  const Scalar tiny = detail::degenerate_length_sq(len1_sq + len2_sq + r.squaredNorm());
  const bool first_is_point = len1_sq <= tiny;
  const bool second_is_point = len2_sq <= tiny;

  if (first_is_point && second_is_point) return detail::make_closest<Scalar>(s1.a_m, s2.a_m);
  if (first_is_point) {
    const ClosestPoints<Scalar> c = closest_segment_point(s2, s1.a_m);
    return {c.on_second_m, c.on_first_m, c.distance_m};
  }
  const Scalar c = d1.dot(r);
  if (second_is_point) return closest_segment_point(s1, s2.a_m);

  const Scalar b = d1.dot(d2);
  const Scalar denom = len1_sq * len2_sq - b * b;  // >= 0, zero when parallel
  Scalar u(0);
  if (denom > math::epsilon<Scalar>() * len1_sq * len2_sq) u = detail::clamp_unit((b * f - c * len2_sq) / denom);
  Scalar w = (b * u + f) / len2_sq;
  if (w < Scalar(0)) {
    w = Scalar(0);
    u = detail::clamp_unit(-c / len1_sq);
  } else if (w > Scalar(1)) {
    w = Scalar(1);
    u = detail::clamp_unit((b - c) / len1_sq);
  }
  return detail::make_closest<Scalar>(s1.a_m + u * d1, s2.a_m + w * d2);
}

}  // namespace ntoa
