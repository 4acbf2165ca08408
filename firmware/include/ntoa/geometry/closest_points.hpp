// SPDX-License-Identifier: Apache-2.0
// ntoa/geometry/closest_points.hpp - closest points between a point and a segment and between two
// segments, robust for parallel and zero-length segments. They give the critical point C_i and the
// minimum distance d_ij of the escape velocity (Lee & Buss 2007, used in the paper's eq. 6).
//
// The work is done on squared distances (one square root per reported distance, not per candidate) and
// on segments in ray form (start, direction, squared length and its reciprocal), which a caller testing
// one link against several edges prepares once per segment instead of once per pair.
#pragma once

#include "ntoa/scalar/types.hpp"

namespace ntoa {

// A zero 3-vector as a member's default: floating-point Eigen vectors are indeterminate when default-constructed
// and are zeroed; Q31.32 values are zero when constructed, so those are built as they are (no second store).
template <typename Scalar>
Vector3<Scalar> zero_vector3() {
  if constexpr (ScalarTraits<Scalar>::kHasExponent) {
    return Vector3<Scalar>::Zero();
  } else {
    return Vector3<Scalar>();
  }
}

template <typename Scalar>
struct Segment {  // zero unless given: an obstacle's unused edges are never indeterminate when copied
  Vector3<Scalar> a_m = zero_vector3<Scalar>();
  Vector3<Scalar> b_m = zero_vector3<Scalar>();
};

template <typename Scalar>
struct ClosestPoints {
  Vector3<Scalar> on_first_m;   // on the first argument (the link)
  Vector3<Scalar> on_second_m;  // on the second argument (the obstacle)
  Scalar distance_m;
};

// A segment as the closest-point formulas use it: points a + u d for u in [0, 1], with its axis-aligned box.
template <typename Scalar>
struct SegmentRay {  // zero unless given, as Segment: an obstacle's unused rays are never indeterminate
  Vector3<Scalar> a_m = zero_vector3<Scalar>();
  Vector3<Scalar> d_m = zero_vector3<Scalar>();  // b - a
  Scalar length_sq{};                            // |d|^2
  Scalar inverse_length_sq{};  // 1 / |d|^2; zero where it is not representable: the segment is then a point
  Vector3<Scalar> box_min_m = zero_vector3<Scalar>();  // componentwise min(a, b)
  Vector3<Scalar> box_max_m = zero_vector3<Scalar>();  // componentwise max(a, b)
};

template <typename Scalar>
SegmentRay<Scalar> ray_of(const Segment<Scalar>& s) {
  SegmentRay<Scalar> ray;
  ray.a_m = s.a_m;
  ray.d_m = s.b_m - s.a_m;
  ray.length_sq = ray.d_m.squaredNorm();
  // Floating point: any length whose reciprocal is finite. Fixed point: 1 / |d|^2 must stay below the
  // range (2^31 in Q31.32), so segments shorter than 2^-15 m (31 um) count as points instead of saturating.
  constexpr double kShortestReciprocal = ScalarTraits<Scalar>::kHasExponent ? 0.0 : 1.0 / 1073741824.0;  // 2^-30
  if (ray.length_sq > lit<Scalar>(kShortestReciprocal)) {
    const Scalar inverse = Scalar(1) / ray.length_sq;
    if (math::is_finite(inverse)) ray.inverse_length_sq = inverse;
  }
  for (int k = 0; k < 3; ++k) {
    const bool a_lower = s.a_m(k) < s.b_m(k);
    ray.box_min_m(k) = a_lower ? s.a_m(k) : s.b_m(k);
    ray.box_max_m(k) = a_lower ? s.b_m(k) : s.a_m(k);
  }
  return ray;
}

// Closest points with the squared distance between them (the form candidates are compared in).
template <typename Scalar>
struct NearestPair {
  Vector3<Scalar> on_first_m;
  Vector3<Scalar> on_second_m;
  Scalar distance_sq{};
};

namespace detail {
template <typename Scalar>
Scalar clamp_unit(Scalar x) {
  if (x < Scalar(0)) return Scalar(0);
  if (x > Scalar(1)) return Scalar(1);
  return x;
}

// Squared lengths at or below this are treated as a point: lengths below eps times the problem's size
// (scale_sq() its square), where the projection onto the segment carries no information any more. In
// fixed point eps^2 times any representable size is below one ulp, so the threshold is exactly zero there
// and the size is not computed.
template <typename Scalar, typename SizeSq>
Scalar degenerate_length_sq(SizeSq scale_sq) {
  if constexpr (ScalarTraits<Scalar>::kHasExponent) {
    return math::epsilon<Scalar>() * math::epsilon<Scalar>() * scale_sq();
  } else {
    return Scalar(0);
  }
}

template <typename Scalar>
NearestPair<Scalar> make_pair(const Vector3<Scalar>& on_first, const Vector3<Scalar>& on_second) {
  return {on_first, on_second, (on_first - on_second).squaredNorm()};
}

// A segment too short for its direction to carry information (or for its reciprocal length to exist).
template <typename Scalar>
bool is_point(const SegmentRay<Scalar>& ray, Scalar tiny_sq) {
  return ray.length_sq <= tiny_sq || ray.inverse_length_sq == Scalar(0);
}

// u in [0, 1] of the point of `ray` nearest to p, given (p - a) . d.
template <typename Scalar>
Scalar parameter_of(const SegmentRay<Scalar>& ray, Scalar projection) {
  return clamp_unit(projection * ray.inverse_length_sq);
}
}  // namespace detail

template <typename Scalar>
ClosestPoints<Scalar> with_distance(const NearestPair<Scalar>& pair) {
  return {pair.on_first_m, pair.on_second_m, math::sqrt(pair.distance_sq)};
}

// Nearest point of the segment to p (first) and p (second). A zero-length segment behaves as its point a.
template <typename Scalar>
NearestPair<Scalar> nearest_to_point(const SegmentRay<Scalar>& s, const Vector3<Scalar>& p_m) {
  const Vector3<Scalar> from_a = p_m - s.a_m;
  Scalar u(0);
  if (!detail::is_point(s, detail::degenerate_length_sq<Scalar>([&] { return s.length_sq + from_a.squaredNorm(); }))) {
    u = detail::parameter_of(s, from_a.dot(s.d_m));
  }
  return detail::make_pair<Scalar>(s.a_m + u * s.d_m, p_m);
}

// Nearest points of segments s1 (parameter u in [0, 1]) and s2 (parameter w in [0, 1]).
// Parallel segments: u is first fixed at 0, w is clamped, then u is re-projected; this still yields a
// closest pair (the distance of parallel segments is attained at an end point of one of them).
template <typename Scalar>
NearestPair<Scalar> nearest_between(const SegmentRay<Scalar>& s1, const SegmentRay<Scalar>& s2) {
  const Vector3<Scalar> r = s1.a_m - s2.a_m;
  const Scalar tiny =
      detail::degenerate_length_sq<Scalar>([&] { return s1.length_sq + s2.length_sq + r.squaredNorm(); });
  const bool first_is_point = detail::is_point(s1, tiny);
  const bool second_is_point = detail::is_point(s2, tiny);

  if (first_is_point && second_is_point) return detail::make_pair<Scalar>(s1.a_m, s2.a_m);
  if (first_is_point) {
    const NearestPair<Scalar> c = nearest_to_point(s2, s1.a_m);
    return {c.on_second_m, c.on_first_m, c.distance_sq};
  }
  if (second_is_point) return nearest_to_point(s1, s2.a_m);

  const Scalar f = s2.d_m.dot(r);
  const Scalar c = s1.d_m.dot(r);
  const Scalar b = s1.d_m.dot(s2.d_m);
  const Scalar lengths = s1.length_sq * s2.length_sq;
  const Scalar denom = lengths - b * b;  // >= 0, zero when parallel
  Scalar u(0);
  if (denom > math::epsilon<Scalar>() * lengths) u = detail::clamp_unit((b * f - c * s2.length_sq) / denom);
  Scalar w = (b * u + f) * s2.inverse_length_sq;
  if (w < Scalar(0)) {
    w = Scalar(0);
    u = detail::parameter_of(s1, -c);
  } else if (w > Scalar(1)) {
    w = Scalar(1);
    u = detail::parameter_of(s1, b - c);
  }
  return detail::make_pair<Scalar>(s1.a_m + u * s1.d_m, s2.a_m + w * s2.d_m);
}

// Squared gap between the axis-aligned boxes of two segments: a lower bound of their squared distance
// that costs at most three multiplies, used to skip candidates that cannot be the nearest.
template <typename Scalar>
Scalar box_gap_sq(const SegmentRay<Scalar>& s1, const SegmentRay<Scalar>& s2) {
  Scalar gap_sq(0);
  for (int k = 0; k < 3; ++k) {
    Scalar gap(0);
    if (s2.box_min_m(k) > s1.box_max_m(k))
      gap = s2.box_min_m(k) - s1.box_max_m(k);
    else if (s1.box_min_m(k) > s2.box_max_m(k))
      gap = s1.box_min_m(k) - s2.box_max_m(k);
    if (gap > Scalar(0)) gap_sq += gap * gap;
  }
  return gap_sq;
}

template <typename Scalar>
Scalar box_gap_sq(const Segment<Scalar>& s1, const Segment<Scalar>& s2) {
  return box_gap_sq(ray_of(s1), ray_of(s2));
}

template <typename Scalar>
ClosestPoints<Scalar> closest_segment_point(const Segment<Scalar>& s, const Vector3<Scalar>& p_m) {
  return with_distance(nearest_to_point(ray_of(s), p_m));
}

template <typename Scalar>
ClosestPoints<Scalar> closest_segment_segment(const Segment<Scalar>& s1, const Segment<Scalar>& s2) {
  return with_distance(nearest_between(ray_of(s1), ray_of(s2)));
}

}  // namespace ntoa
