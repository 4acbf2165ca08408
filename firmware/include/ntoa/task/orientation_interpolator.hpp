// SPDX-License-Identifier: Apache-2.0
// ntoa/task/orientation_interpolator.hpp - the pose task's q_d and omega_d at the control rate from a
// planner's knots (the orientation rows of the task of eq. (5)-(6) extended to the pose, as
// kinematics/orientation_error.hpp). Each knot is a unit quaternion q and an angular velocity omega (in the
// world) at a time. Between two knots the four components follow the cubic Hermite curve (the position
// interpolator's basis, setpoint_interpolator.hpp) from q0 to q1 with the end derivatives
// q_dot = 1/2 (0, omega) q, and q_d is that curve normalised; omega_d = 2 vec(p_dot conj(p)) / |p|^2 is the
// angular velocity of the normalised curve p / |p| (the p-parallel part of p_dot turns nothing). At the
// knots q_d and omega_d are the knot's. No trigonometry, bounded work, no heap.
//
// Its knots keep step with the position interpolator's (SetpointInterpolator): the same start, an add()
// after each accepted position knot with the same time and the same now, the same at(); so a pose knot is
// accepted or refused as one. Past the newest knot the orientation brakes to rest, as the position does:
// p(tau) = q + (tau - tau^2 / (2 T)) q_dot, normalised, with T = |omega| / alpha (the angular acceleration
// limit), then holds where it came to rest. Before normalising that is a constant deceleration from omega to
// zero (the cubic Hermite to q + q_dot T / 2 with zero end derivative is exactly this quadratic); the
// normalised curve turns by 2 atan(|omega| T / 4) about omega's axis, against the constant deceleration's
// |omega| T / 2 (1.6 % less at |omega| = 3 rad/s and alpha = 10 rad/s^2), and its angular acceleration
// exceeds alpha by the normalisation's curvature, 4 % at that speed (the test measures both).
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/task/setpoint_interpolator.hpp"

namespace ntoa {

template <typename Scalar>
struct OrientationKnot {
  std::uint64_t time_us = 0;
  UnitQuaternion<Scalar> q;
  Vector3<Scalar> angular_velocity_radps = Vector3<Scalar>::Zero();
};

// q_d and omega_d at a time.
template <typename Scalar>
struct OrientationPoint {
  UnitQuaternion<Scalar> q;
  Vector3<Scalar> angular_velocity_radps = Vector3<Scalar>::Zero();
};

template <typename Scalar, int Knots>
class OrientationInterpolator {
  static_assert(Knots >= 2, "a segment needs two knots");

 public:
  using Reference = OrientationPoint<Scalar>;

  // Past the newest knot the orientation brakes at max_angular_acceleration_radps2 (> 0).
  explicit OrientationInterpolator(Scalar max_angular_acceleration_radps2) : alpha_(max_angular_acceleration_radps2) {}

  // The loop enters OPERATIONAL holding `q` (the tool's) at rest.
  void start(const UnitQuaternion<Scalar>& q, std::uint64_t now_us) {
    count_ = 1;
    knots_[0] = {now_us, q, Vector3<Scalar>::Zero()};
  }
  // Whether knot k turns from where its segment would start (the newest knot, or the reference at now_us
  // past it) by no more than max_speed_radps over the segment's time: 2 (1 - |q0 . q1|) <= (w T / 2)^2, a
  // bound from the chord of unit quaternions (4 sin^2(angle / 4) <= (angle / 2)^2). Before add().
  bool turn_within(const OrientationKnot<Scalar>& k, std::uint64_t now_us, Scalar max_speed_radps) const {
    if (count_ == 0) return false;
    const OrientationKnot<Scalar>& newest = knots_[static_cast<std::size_t>(count_ - 1)];
    const std::uint64_t from_us = newest.time_us < now_us ? now_us : newest.time_us;
    if (k.time_us <= from_us) return false;
    const UnitQuaternion<Scalar> from = newest.time_us < now_us ? reference(now_us).q : newest.q;
    const Scalar dot = math::abs(from.w * k.q.w + from.x * k.q.x + from.y * k.q.y + from.z * k.q.z);
    const Scalar half_turn = max_speed_radps * seconds_of_us<Scalar>(k.time_us - from_us) / Scalar(2);
    return Scalar(2) * (Scalar(1) - dot) <= half_turn * half_turn;
  }
  // After the position interpolator accepted the knot of k.time_us at now_us (start() came first). Its q
  // is stored normalised.
  void add(OrientationKnot<Scalar> k, std::uint64_t now_us) {
    if (count_ == 0) return;
    if (knots_[static_cast<std::size_t>(count_ - 1)].time_us < now_us) anchor_at(now_us);
    if (count_ == Knots) drop_oldest();
    const Scalar n = math::sqrt(k.q.squared_norm());
    // q and -q are one rotation: the curve must not take the long way round.
    const UnitQuaternion<Scalar>& newest = knots_[static_cast<std::size_t>(count_ - 1)].q;
    const Scalar sign =
        newest.w * k.q.w + newest.x * k.q.x + newest.y * k.q.y + newest.z * k.q.z < Scalar(0) ? Scalar(-1) : Scalar(1);
    k.q = {sign * k.q.w / n, sign * k.q.x / n, sign * k.q.y / n, sign * k.q.z / n};
    knots_[static_cast<std::size_t>(count_++)] = k;
  }
  Reference at(std::uint64_t now_us) {
    while (count_ >= 2 && knots_[1].time_us <= now_us) drop_oldest();
    return reference(now_us);
  }
  Reference reference(std::uint64_t now_us) const {
    int k = 0;
    while (k + 1 < count_ && knots_[static_cast<std::size_t>(k) + 1].time_us <= now_us) ++k;
    const OrientationKnot<Scalar>& a = knots_[static_cast<std::size_t>(k)];
    if (k + 1 < count_ && now_us >= a.time_us) return hermite(a, knots_[static_cast<std::size_t>(k) + 1], now_us);
    if (count_ == 0) return Reference{};
    if (now_us <= a.time_us) return {a.q, a.angular_velocity_radps};
    return braking(a, now_us);
  }

 private:
  using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
  static Vector4 components(const UnitQuaternion<Scalar>& q) { return Vector4(q.w, q.x, q.y, q.z); }
  // q_dot = 1/2 (0, omega) q, as components.
  static Vector4 derivative(const UnitQuaternion<Scalar>& q, const Vector3<Scalar>& omega) {
    const Vector3<Scalar> v = q.vec();
    const Vector3<Scalar> u = q.w * omega + omega.cross(v);
    const Scalar half = lit<Scalar>(0.5);
    return Vector4(-half * omega.dot(v), half * u(0), half * u(1), half * u(2));
  }
  static Reference hermite(const OrientationKnot<Scalar>& a, const OrientationKnot<Scalar>& b, std::uint64_t now_us) {
    const Scalar t = seconds_of_us<Scalar>(b.time_us - a.time_us);
    const HermiteWeights<Scalar> w = hermite_weights(seconds_of_us<Scalar>(now_us - a.time_us) / t);
    const Vector4 q0 = components(a.q), q1 = components(b.q);
    const Vector4 td0 = t * derivative(a.q, a.angular_velocity_radps),
                  td1 = t * derivative(b.q, b.angular_velocity_radps);
    const Vector4 p = w.h00 * q0 + w.h10 * td0 + w.h01 * q1 + w.h11 * td1;
    return normalised(p, (w.d00 * (q0 - q1) + w.d10 * td0 + w.d11 * td1) / t);
  }
  // From knot a (the newest, before now_us) to rest at the angular acceleration limit, then at rest.
  Reference braking(const OrientationKnot<Scalar>& a, std::uint64_t now_us) const {
    const Scalar speed = math::sqrt(a.angular_velocity_radps.squaredNorm());
    if (!(speed > Scalar(0))) return {a.q, Vector3<Scalar>::Zero()};
    const Scalar stop_s = speed / alpha_;
    if (!(stop_s > Scalar(0))) return {a.q, Vector3<Scalar>::Zero()};  // a stop shorter than the scalar resolves
    const std::uint64_t since_us = now_us - a.time_us;
    const Scalar since_s = seconds_of_us<Scalar>(since_us < 10000000u ? since_us : 10000000u);
    const Scalar tau = since_s < stop_s ? since_s : stop_s;
    const Vector4 d = derivative(a.q, a.angular_velocity_radps);
    const Scalar left = Scalar(1) - tau / stop_s;  // of the knot's rate
    return normalised(components(a.q) + (tau * (Scalar(1) + left) / Scalar(2)) * d, left * d);
  }
  // The point p / |p| of the unit sphere and its angular velocity from p_dot.
  static Reference normalised(const Vector4& p, const Vector4& p_dot) {
    const Scalar n2 = p.squaredNorm(), n = math::sqrt(n2);
    const Vector3<Scalar> pv(p(1), p(2), p(3)), dv(p_dot(1), p_dot(2), p_dot(3));
    Reference out;
    out.q = {p(0) / n, p(1) / n, p(2) / n, p(3) / n};
    out.angular_velocity_radps = (Scalar(2) / n2) * (p(0) * dv - p_dot(0) * pv - dv.cross(pv));
    return out;
  }
  void anchor_at(std::uint64_t now_us) {
    const Reference here = reference(now_us);
    count_ = 1;
    knots_[0] = {now_us, here.q, here.angular_velocity_radps};
  }
  void drop_oldest() {
    for (int k = 1; k < count_; ++k) knots_[static_cast<std::size_t>(k - 1)] = knots_[static_cast<std::size_t>(k)];
    --count_;
  }

  Scalar alpha_;
  std::array<OrientationKnot<Scalar>, Knots> knots_{};
  int count_ = 0;
};

}  // namespace ntoa
