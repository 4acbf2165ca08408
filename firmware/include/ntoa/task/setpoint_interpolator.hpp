// SPDX-License-Identifier: Apache-2.0
// ntoa/task/setpoint_interpolator.hpp - r_d and r_d_dot of eq. (6) at the control rate from a planner's
// setpoints: each setpoint is a knot (time, position, velocity) of a cubic Hermite curve, so the
// reference is continuous in position and velocity and passes every knot with its velocity. A setpoint is
// accepted only if the segment it ends keeps the configured speed and acceleration, otherwise rejected and
// counted by reason (the previous knots are kept). Past the newest knot (the planner late or silent) the
// reference brakes from that knot's velocity to rest at the acceleration limit and holds there.
//
// Why the acceleration check is exact (to the scalar's rounding): on a Hermite segment of duration T the
// acceleration is affine in time, a(0) = (6 dp - (4 v0 + 2 v1) T) / T^2 and a(T) = (-6 dp + (2 v0 + 4 v1) T) /
// T^2 (dp = p1 - p0), so its norm is largest at an end. The speed is then at most (|v0| + |v1| + A T) / 2 with
// A = max |a| (from either end the speed grows by at most A per second): a bound, not the maximum, so a
// segment near the limit may be refused that would have kept it. The workspace box holds the knots and the
// point where braking from a knot would stop (|v|^2 / 2A further on); between two knots a segment may
// bulge beyond the box by its curvature (less than A T^2 / 8).
//
// Fixed capacity (Knots, kept in time order), no heap, bounded work per call.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/scalar_traits.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa {

// The cubic Hermite basis at s = (t - t0) / T in [0, 1]: p(s) = h00 p0 + h10 T v0 + h01 p1 + h11 T v1, and
// dp/dt = (d00 p0 + d10 T v0 + d01 p1 + d11 T v1) / T (d01 = -d00). The orientation interpolator's (the
// position's hermite() writes it out, for its stack).
template <typename Scalar>
struct HermiteWeights {
  Scalar h00, h10, h01, h11, d00, d10, d11;
};
template <typename Scalar>
HermiteWeights<Scalar> hermite_weights(Scalar s) {
  const Scalar s2 = s * s, s3 = s2 * s;
  return {Scalar(2) * s3 - Scalar(3) * s2 + Scalar(1),
          s3 - Scalar(2) * s2 + s,
          Scalar(3) * s2 - Scalar(2) * s3,
          s3 - s2,
          Scalar(6) * s2 - Scalar(6) * s,
          Scalar(3) * s2 - Scalar(4) * s + Scalar(1),
          Scalar(3) * s2 - Scalar(2) * s};
}

template <typename Scalar>
struct Setpoint {
  std::uint32_t sequence = 0;  // newer setpoints have larger numbers (mod 2^32)
  std::uint64_t time_us = 0;   // when the tool should be there, on the controller's clock
  Vector3<Scalar> position_m = Vector3<Scalar>::Zero();
  Vector3<Scalar> velocity_mps = Vector3<Scalar>::Zero();
};

template <typename Scalar>
struct SetpointLimits {
  Scalar max_speed_mps;
  Scalar max_acceleration_mps2;
  Vector3<Scalar> workspace_min_m, workspace_max_m;  // an axis-aligned box the positions must lie in
  std::uint32_t max_interval_us = 20000;             // the longest segment: 50 Hz setpoints (at most 10 s)
  std::uint32_t min_interval_us = 1000;              // the shortest: one control period at 1 kHz

  // Positive finite limits, an ordered box, and 0 < min_interval_us <= max_interval_us <= 10 s.
  bool is_valid() const {
    if (!math::is_finite(max_speed_mps) || !math::is_finite(max_acceleration_mps2)) return false;
    if (!(max_speed_mps > Scalar(0)) || !(max_acceleration_mps2 > Scalar(0))) return false;
    if (!all_finite(workspace_min_m) || !all_finite(workspace_max_m)) return false;
    for (int i = 0; i < 3; ++i) {
      if (workspace_min_m(i) > workspace_max_m(i)) return false;
    }
    return min_interval_us > 0 && min_interval_us <= max_interval_us && max_interval_us <= 10000000u;
  }
};

// not_started: before start(), or with limits that are not valid; too_soon: a segment shorter than
// min_interval_us (in Q31.32 T^2 of a few microseconds is not representable); queue_full: the knots
// ahead of now fill the interpolator.
enum class SetpointReject : std::uint8_t {
  not_started,
  not_finite,
  out_of_sequence,
  late,
  too_soon,
  too_far_ahead,
  queue_full,
  out_of_workspace,
  too_fast,
  too_abrupt,
  count
};
inline constexpr EnumNames<SetpointReject> kSetpointRejectNames{{"not_started", "not_finite", "out_of_sequence", "late",
                                                                 "too_soon", "too_far_ahead", "queue_full",
                                                                 "out_of_workspace", "too_fast", "too_abrupt"}};
static_assert(names_complete(kSetpointRejectNames), "every SetpointReject has a name");
constexpr const char* to_string(SetpointReject r) { return enum_name(r, kSetpointRejectNames); }

template <typename Scalar>
struct TaskPoint {
  Vector3<Scalar> position_m;
  Vector3<Scalar> velocity_mps;
};

template <typename Scalar, int Knots = 4>
class SetpointInterpolator {
  static_assert(Knots >= 3, "the current segment's two knots and one ahead");

 public:
  explicit SetpointInterpolator(const SetpointLimits<Scalar>& limits) : limits_(limits) {}

  // The reference starts at rest at `position_m` at `now_us` (the tool where it is): the first knot. False
  // (and every setpoint refused as not_started) when the limits are not valid.
  bool start(const Vector3<Scalar>& position_m, std::uint64_t now_us) {
    count_ = limits_.is_valid() ? 1 : 0;
    knots_[0] = {last_sequence_, now_us, position_m, Vector3<Scalar>::Zero()};
    synchronised_ = false;
    return count_ == 1;
  }

  // Accepts s as the newest knot, or rejects it (counted; nothing changes). A setpoint offered after the
  // newest knot's time starts its segment from where the reference is now. now_us is the clock at() is
  // given, and never goes back.
  bool offer(const Setpoint<Scalar>& s, std::uint64_t now_us) {
    if (count_ == 0) return reject(SetpointReject::not_started);
    const auto why = first_fault(s, now_us);
    if (why != SetpointReject::count) return reject(why);
    if (knots_[static_cast<std::size_t>(count_ - 1)].time_us < now_us) anchor_at(now_us);
    if (count_ == Knots) drop_oldest();
    knots_[static_cast<std::size_t>(count_++)] = s;
    last_sequence_ = s.sequence;
    synchronised_ = true;
    return true;
  }

  // r_d and r_d_dot at now_us; knots wholly in the past are let go.
  TaskPoint<Scalar> at(std::uint64_t now_us) {
    while (count_ >= 2 && knots_[1].time_us <= now_us) drop_oldest();
    return reference(now_us);
  }
  // The same without letting knots go.
  TaskPoint<Scalar> reference(std::uint64_t now_us) const {
    int k = 0;
    while (k + 1 < count_ && knots_[static_cast<std::size_t>(k) + 1].time_us <= now_us) ++k;
    const Setpoint<Scalar>& a = knots_[static_cast<std::size_t>(k)];
    if (k + 1 < count_ && now_us >= a.time_us) return hermite(a, knots_[static_cast<std::size_t>(k) + 1], now_us);
    return braking(a, now_us < a.time_us ? a.time_us : now_us);
  }

  // Past the newest knot: the reference brakes or holds.
  bool past_newest(std::uint64_t now_us) const { return count_ >= 1 && newest_time_us() < now_us; }
  std::uint64_t newest_time_us() const {
    return count_ >= 1 ? knots_[static_cast<std::size_t>(count_ - 1)].time_us : 0;
  }
  std::uint32_t rejected(SetpointReject r) const { return rejected_[static_cast<std::size_t>(r)]; }

 private:
  bool reject(SetpointReject r) {
    ++rejected_[static_cast<std::size_t>(r)];
    return false;
  }
  SetpointReject first_fault(const Setpoint<Scalar>& s, std::uint64_t now_us) const;
  void anchor_at(std::uint64_t now_us) {
    const TaskPoint<Scalar> here = reference(now_us);
    count_ = 1;
    knots_[0] = {last_sequence_, now_us, here.position_m, here.velocity_mps};
  }
  void drop_oldest() {
    for (int k = 1; k < count_; ++k) knots_[static_cast<std::size_t>(k - 1)] = knots_[static_cast<std::size_t>(k)];
    --count_;
  }
  static Scalar seconds(std::uint64_t us) {  // at most 10 s (the braking is over by then at any sane limit)
    return seconds_of_us<Scalar>(us < 10000000u ? us : 10000000u);
  }
  static Scalar norm(const Vector3<Scalar>& v) { return math::sqrt(v.squaredNorm()); }
  bool inside(const Vector3<Scalar>& p) const {
    for (int i = 0; i < 3; ++i) {
      if (p(i) < limits_.workspace_min_m(i) || p(i) > limits_.workspace_max_m(i)) return false;
    }
    return true;
  }
  // Where braking from knot s at the acceleration limit comes to rest.
  Vector3<Scalar> stopping_point(const Setpoint<Scalar>& s) const {
    const Scalar speed = norm(s.velocity_mps);
    if (!(speed > Scalar(0))) return s.position_m;
    return s.position_m + (speed / (Scalar(2) * limits_.max_acceleration_mps2)) * s.velocity_mps;
  }
  static TaskPoint<Scalar> hermite(const Setpoint<Scalar>& a, const Setpoint<Scalar>& b, std::uint64_t now_us);
  TaskPoint<Scalar> braking(const Setpoint<Scalar>& a, std::uint64_t now_us) const;

  SetpointLimits<Scalar> limits_;
  std::array<Setpoint<Scalar>, Knots> knots_{};
  int count_ = 0;
  std::uint32_t last_sequence_ = 0;
  bool synchronised_ = false;  // a setpoint accepted since start(): the next must be newer
  std::array<std::uint32_t, static_cast<std::size_t>(SetpointReject::count)> rejected_{};
};

template <typename Scalar, int Knots>
SetpointReject SetpointInterpolator<Scalar, Knots>::first_fault(const Setpoint<Scalar>& s, std::uint64_t now_us) const {
  if (!all_finite(s.position_m) || !all_finite(s.velocity_mps)) return SetpointReject::not_finite;
  if (synchronised_ && static_cast<std::int32_t>(s.sequence - last_sequence_) <= 0)
    return SetpointReject::out_of_sequence;
  const Setpoint<Scalar>& newest = knots_[static_cast<std::size_t>(count_ - 1)];
  const std::uint64_t from_us = newest.time_us < now_us ? now_us : newest.time_us;
  if (s.time_us <= from_us) return SetpointReject::late;
  if (s.time_us - from_us < limits_.min_interval_us) return SetpointReject::too_soon;
  if (s.time_us - from_us > limits_.max_interval_us) return SetpointReject::too_far_ahead;
  if (count_ == Knots && knots_[1].time_us > now_us) return SetpointReject::queue_full;
  if (!inside(s.position_m) || !inside(stopping_point(s))) return SetpointReject::out_of_workspace;
  // The segment it would end: from the newest knot, or from where the reference is now.
  const TaskPoint<Scalar> from =
      newest.time_us < now_us ? reference(now_us) : TaskPoint<Scalar>{newest.position_m, newest.velocity_mps};
  const Scalar t = seconds(s.time_us - from_us);
  const Vector3<Scalar> dp = s.position_m - from.position_m;
  const Vector3<Scalar> a0 = ((Scalar(6) * dp / t - (Scalar(4) * from.velocity_mps + Scalar(2) * s.velocity_mps))) / t;
  const Vector3<Scalar> a1 = ((Scalar(2) * from.velocity_mps + Scalar(4) * s.velocity_mps) - Scalar(6) * dp / t) / t;
  const Scalar a0_norm = norm(a0), a1_norm = norm(a1);
  const Scalar a_max = a0_norm > a1_norm ? a0_norm : a1_norm;
  if (a_max > limits_.max_acceleration_mps2) return SetpointReject::too_abrupt;
  if ((norm(from.velocity_mps) + norm(s.velocity_mps) + a_max * t) / Scalar(2) > limits_.max_speed_mps)
    return SetpointReject::too_fast;
  return SetpointReject::count;
}

template <typename Scalar, int Knots>
TaskPoint<Scalar> SetpointInterpolator<Scalar, Knots>::hermite(const Setpoint<Scalar>& a, const Setpoint<Scalar>& b,
                                                               std::uint64_t now_us) {
  // hermite_weights' basis, written out: through the weights' struct this frame took 912 bytes of the
  // Cortex-M3's stack in Q31.32 against 248 (the step stack budget, tests/target/budget.py).
  const Scalar t = seconds(b.time_us - a.time_us);
  const Scalar s = seconds(now_us - a.time_us) / t, s2 = s * s, s3 = s2 * s;
  const Vector3<Scalar> tv0 = t * a.velocity_mps, tv1 = t * b.velocity_mps;
  TaskPoint<Scalar> out;
  out.position_m = (Scalar(2) * s3 - Scalar(3) * s2 + Scalar(1)) * a.position_m + (s3 - Scalar(2) * s2 + s) * tv0 +
                   (Scalar(3) * s2 - Scalar(2) * s3) * b.position_m + (s3 - s2) * tv1;
  out.velocity_mps = ((Scalar(6) * s2 - Scalar(6) * s) * (a.position_m - b.position_m) +
                      (Scalar(3) * s2 - Scalar(4) * s + Scalar(1)) * tv0 + (Scalar(3) * s2 - Scalar(2) * s) * tv1) /
                     t;
  return out;
}

// From knot a at its velocity v, decelerating at the limit along -v until at rest: p = p_a + v tau - A tau^2 / 2 u.
template <typename Scalar, int Knots>
TaskPoint<Scalar> SetpointInterpolator<Scalar, Knots>::braking(const Setpoint<Scalar>& a, std::uint64_t now_us) const {
  const Scalar speed = norm(a.velocity_mps);
  if (!(speed > Scalar(0))) return {a.position_m, Vector3<Scalar>::Zero()};
  const Vector3<Scalar> u = a.velocity_mps / speed;
  const Scalar accel = limits_.max_acceleration_mps2, stop_s = speed / accel;
  Scalar tau = seconds(now_us - a.time_us);
  if (tau > stop_s) tau = stop_s;
  return {a.position_m + (speed * tau - accel * tau * tau / Scalar(2)) * u, (speed - accel * tau) * u};
}

}  // namespace ntoa
