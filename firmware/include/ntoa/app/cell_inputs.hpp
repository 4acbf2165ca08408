// SPDX-License-Identifier: Apache-2.0
// ntoa/app/cell_inputs.hpp - the control loop's inputs from the cell over the bus: TASK_SETPOINT
// frames from a planner become knots of the setpoint interpolator (r_d, r_d_dot of eq. (6) at the control
// rate), OBSTACLE_UPDATE frames from a perception system become obstacle tracks (predicted at their own
// velocity, which the damper's rate term takes). Every frame is checked before it is used: length, the
// CRC-16 profile (e2e_long.hpp), the SYNC it names (at most 255 cycles back), every field's range; a refusal
// is counted by reason and changes nothing (the interpolator counts its own reasons). And the staleness
// policy (docs/protocol.md, "The cell's inputs"): past the newest knot the reference brakes to rest at the
// acceleration limit (hold) and `setpoint_timeout_us` later the loop stops; an obstacle track older than
// `obstacle_age_limit_us` reduces the speed, one older than `obstacle_timeout_us` stops the loop (the
// track predicts at its velocity until then).
// The pose task's knots carry the orientation too (q_d, omega_d: orientation_interpolator.hpp), refused as
// out_of_range unless q is of unit length (within 1e-3), |omega| within max_angular_speed_radps and the
// turn from where its segment starts within that speed over the segment's time; past the newest knot the
// orientation brakes to rest at max_angular_acceleration_radps2, as the position does at its limit.
// The time base is the loop's: cycles x period, in microseconds. No heap; bounded work per frame.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "ntoa/app/cell_policy.hpp"
#include "ntoa/control/step_result.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/geometry/obstacle_track.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/task/orientation_interpolator.hpp"
#include "ntoa/task/setpoint_interpolator.hpp"

namespace ntoa::app {

constexpr double kMaxObstacleRadius = 2.0;       // m
constexpr std::uint64_t kMaxSyncAgeCycles = 16;  // the oldest SYNC a cell frame may name

// The pose task's part of CellInputs: the orientation of its knots (empty for the position task, so the
// position task's inputs take no more memory).
template <typename Scalar, int Knots, int TaskDim>
class CellOrientation {
 protected:
  explicit CellOrientation(const CellPolicy<Scalar>&) {}
};
template <typename Scalar, int Knots>
class CellOrientation<Scalar, Knots, kPoseTask> {
 protected:
  explicit CellOrientation(const CellPolicy<Scalar>& policy) : orientation_(policy.max_angular_acceleration_radps2) {}
  OrientationInterpolator<Scalar, Knots>& orientation_interpolator() { return orientation_; }
  const OrientationInterpolator<Scalar, Knots>& orientation_interpolator() const { return orientation_; }

 private:
  OrientationInterpolator<Scalar, Knots> orientation_;
};

template <typename Scalar, int MaxObstacles, int Knots = 4, int TaskDim = kPositionTask>
class CellInputs : private CellOrientation<Scalar, Knots, TaskDim> {
 public:
  explicit CellInputs(const CellPolicy<Scalar>& policy)
      : CellOrientation<Scalar, Knots, TaskDim>(policy),
        policy_(policy),
        interpolator_(policy.setpoints),
        tracks_(make_tracks(policy.obstacle_timeout_us)) {}

  static constexpr bool owns(std::uint32_t id) {
    return id == protocol::kTaskSetpointId || id == protocol::kObstacleUpdateId;
  }
  bool is_valid() const { return policy_.is_valid(); }

  // The loop enters OPERATIONAL with the tool at `tool_m`: the reference starts there at rest, and the
  // streams resynchronise (the tracks are kept: what perception saw is still true).
  void start(const Vector3<Scalar>& tool_m, std::uint64_t now_us) {
    interpolator_.start(tool_m, now_us);
    started_us_ = now_us;
    setpoint_checker_.resync();
    obstacle_checker_.resync();
    has_sequence_ = false;
  }

  // A frame of an owned id, received in cycle `cycle` of `period_us`, for a loop of `slots` obstacles.
  void take(const hal::CanFrame& f, std::uint64_t cycle, std::uint32_t period_us, int slots) {
    if (f.id == protocol::kTaskSetpointId)
      take_setpoint(f, cycle, period_us);
    else
      take_obstacle(f, cycle, period_us, slots);
  }

  // The pose task's start: the orientation held at rest is the tool's, `tool_q`.
  template <int D = TaskDim, std::enable_if_t<D == kPoseTask, int> = 0>
  void start(const Vector3<Scalar>& tool_m, const UnitQuaternion<Scalar>& tool_q, std::uint64_t now_us) {
    start(tool_m, now_us);
    this->orientation_interpolator().start(tool_q, now_us);
  }

  TaskPoint<Scalar> reference(std::uint64_t now_us) { return interpolator_.at(now_us); }
  template <int D = TaskDim, std::enable_if_t<D == kPoseTask, int> = 0>
  OrientationPoint<Scalar> orientation(std::uint64_t now_us) {
    return this->orientation_interpolator().at(now_us);
  }
  bool tracked(int slot) const { return tracks_[idx(slot)].has_update(); }
  Obstacle<Scalar> obstacle(int slot, std::uint64_t now_us) const { return tracks_[idx(slot)].at(now_us); }

  CellVerdict verdict(std::uint64_t now_us) const {
    std::uint64_t oldest = 0;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const bool perceived = k < 32 && ((policy_.perceived_slots >> k) & 1u) != 0;
      const std::uint64_t since_start = now_us > started_us_ ? now_us - started_us_ : 0;
      const std::uint64_t age = tracks_[k].has_update() ? tracks_[k].age_us(now_us) : (perceived ? since_start : 0);
      if (age > oldest) oldest = age;
    }
    if (interpolator_.past_newest(now_us) && now_us - interpolator_.newest_time_us() > policy_.setpoint_timeout_us) {
      return CellVerdict::setpoint_stale;
    }
    if (oldest > policy_.obstacle_timeout_us) return CellVerdict::obstacle_stale;
    if (oldest > policy_.obstacle_age_limit_us) return CellVerdict::reduced_speed;
    return interpolator_.past_newest(now_us) ? CellVerdict::holding : CellVerdict::go;
  }
  Scalar reduced_speed_fraction() const { return policy_.reduced_speed_fraction; }

  std::uint32_t rejected(CellReject r) const { return rejected_[static_cast<std::size_t>(r)]; }
  std::uint32_t setpoint_rejected(SetpointReject r) const { return interpolator_.rejected(r); }
  std::uint32_t setpoints_accepted() const { return setpoints_accepted_; }
  std::uint32_t obstacle_updates_accepted() const { return obstacles_accepted_; }

 private:
  static constexpr std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  static Scalar length_of(std::int32_t raw) {
    return ScalarTraits<Scalar>::from_binary_fraction(raw, protocol::kCellLengthFractionBits);
  }
  static Vector3<Scalar> vector_of(const std::int32_t (&raw)[3]) {
    return {length_of(raw[0]), length_of(raw[1]), length_of(raw[2])};
  }
  static UnitQuaternion<Scalar> orientation_of(const std::int32_t (&raw)[4]) {
    const auto c = [&raw](int i) {
      return ScalarTraits<Scalar>::from_binary_fraction(raw[i], protocol::kQuaternionFractionBits);
    };
    return {c(0), c(1), c(2), c(3)};
  }

  bool count(CellReject r) {
    auto& n = rejected_[static_cast<std::size_t>(r)];
    if (n < UINT32_MAX) ++n;
    return false;
  }

  // Length and E2E (a counter gap resynchronises, as the joint states do) then the SYNC the frame names:
  // its time in the loop's clock, or false (counted).
  bool admit(const hal::CanFrame& f, std::size_t bytes, protocol::E2eLongChecker& checker, std::uint64_t cycle,
             std::uint32_t period_us, std::uint64_t& sync_time_us) {
    if (f.length != bytes) return count(CellReject::wrong_length);
    switch (checker.check(f.data, bytes)) {
      case protocol::E2eStatus::ok:
      case protocol::E2eStatus::ok_some_lost: break;
      case protocol::E2eStatus::wrong_crc:
      case protocol::E2eStatus::too_short:
      case protocol::E2eStatus::count: return count(CellReject::wrong_crc);
      case protocol::E2eStatus::repeated: return count(CellReject::repeated);
      case protocol::E2eStatus::wrong_sequence: checker.resync(); return count(CellReject::wrong_sequence);
    }
    const std::uint64_t back = (cycle - f.data[3]) & 0xFFu;  // the latest cycle with that low byte
    if (back > cycle || back > kMaxSyncAgeCycles) return count(CellReject::stale_sync);
    sync_time_us = (cycle - back) * period_us;
    return true;
  }

  void take_setpoint(const hal::CanFrame& f, std::uint64_t cycle, std::uint32_t period_us);
  void take_obstacle(const hal::CanFrame& f, std::uint64_t cycle, std::uint32_t period_us, int slots);

  static std::array<ObstacleTrack<Scalar>, static_cast<std::size_t>(MaxObstacles)> make_tracks(
      std::uint32_t age_limit_us) {
    std::array<ObstacleTrack<Scalar>, static_cast<std::size_t>(MaxObstacles)> t{};
    for (auto& track : t) track = ObstacleTrack<Scalar>(age_limit_us);
    return t;
  }

  CellPolicy<Scalar> policy_;
  SetpointInterpolator<Scalar, Knots> interpolator_;
  std::array<ObstacleTrack<Scalar>, static_cast<std::size_t>(MaxObstacles)> tracks_;
  protocol::E2eLongChecker setpoint_checker_{protocol::kTaskSetpointId, 15};  // a planner's frames may be lost in runs
  protocol::E2eLongChecker obstacle_checker_{protocol::kObstacleUpdateId, 15};
  std::array<std::uint32_t, static_cast<std::size_t>(CellReject::count)> rejected_{};
  std::uint32_t setpoints_accepted_ = 0, obstacles_accepted_ = 0;
  std::uint64_t started_us_ = 0;  // when the loop entered OPERATIONAL
  std::uint32_t sequence_ = 0;    // the last accepted setpoint's, extended from the wire's 16 bits
  bool has_sequence_ = false;
};

template <typename Scalar, int MaxObstacles, int Knots, int TaskDim>
void CellInputs<Scalar, MaxObstacles, Knots, TaskDim>::take_setpoint(const hal::CanFrame& f, std::uint64_t cycle,
                                                                     std::uint32_t period_us) {
  std::uint64_t sync_us = 0;
  if (!admit(f, protocol::kTaskSetpointBytes, setpoint_checker_, cycle, period_us, sync_us)) return;
  const protocol::TaskSetpointWire w = protocol::decode_task_setpoint(f.data);
  if (w.lead_us == 0) return static_cast<void>(count(CellReject::out_of_range));
  Setpoint<Scalar> s;
  // The wire's 16-bit number extended around the last accepted one: a newer knot is within 2^15 ahead.
  const auto step =
      static_cast<std::int16_t>(static_cast<std::uint16_t>(w.sequence - static_cast<std::uint16_t>(sequence_)));
  s.sequence = has_sequence_ ? sequence_ + static_cast<std::uint32_t>(static_cast<std::int32_t>(step)) : w.sequence;
  s.time_us = sync_us + w.lead_us;
  s.position_m = vector_of(w.position_q28);
  s.velocity_mps = vector_of(w.velocity_q28);
  if constexpr (TaskDim == kPoseTask) {
    const OrientationKnot<Scalar> o{s.time_us, orientation_of(w.orientation_q30), vector_of(w.angular_velocity_q28)};
    const Scalar limit = policy_.max_angular_speed_radps;
    if (!o.q.is_valid() || o.angular_velocity_radps.squaredNorm() > limit * limit ||
        !this->orientation_interpolator().turn_within(o, cycle * period_us, limit)) {
      return static_cast<void>(count(CellReject::out_of_range));
    }
    if (!interpolator_.offer(s, cycle * period_us)) return;
    this->orientation_interpolator().add(o, cycle * period_us);
  } else if (!interpolator_.offer(s, cycle * period_us)) {
    return;
  }
  sequence_ = s.sequence;
  has_sequence_ = true;
  if (setpoints_accepted_ < UINT32_MAX) ++setpoints_accepted_;
}

template <typename Scalar, int MaxObstacles, int Knots, int TaskDim>
void CellInputs<Scalar, MaxObstacles, Knots, TaskDim>::take_obstacle(const hal::CanFrame& f, std::uint64_t cycle,
                                                                     std::uint32_t period_us, int slots) {
  std::uint64_t sync_us = 0;
  if (!admit(f, protocol::kObstacleUpdateBytes, obstacle_checker_, cycle, period_us, sync_us)) return;
  const protocol::ObstacleUpdateWire w = protocol::decode_obstacle_update(f.data);
  // A policy that names perceived slots keeps the others (fixtures) as configured: an update for one is refused.
  const bool fixture =
      policy_.perceived_slots != 0 && (w.slot >= 32 || ((policy_.perceived_slots >> w.slot) & 1u) == 0);
  if (w.slot >= slots || w.slot >= MaxObstacles || fixture) return static_cast<void>(count(CellReject::unknown_slot));
  const Vector3<Scalar> a = vector_of(w.a_q28), b = vector_of(w.b_q28), v = vector_of(w.velocity_q28);
  const Scalar radius = length_of(w.radius_q28);
  if (w.radius_q28 < 0 || radius > lit<Scalar>(kMaxObstacleRadius) ||
      v.squaredNorm() > policy_.max_obstacle_speed_mps * policy_.max_obstacle_speed_mps) {
    return static_cast<void>(count(CellReject::out_of_range));
  }
  const auto kind = static_cast<ObstacleKind>(w.shape);
  const bool point_like = kind == ObstacleKind::point || kind == ObstacleKind::sphere;
  const bool same_ends = w.a_q28[0] == w.b_q28[0] && w.a_q28[1] == w.b_q28[1] && w.a_q28[2] == w.b_q28[2];
  if (!(point_like || kind == ObstacleKind::segment || kind == ObstacleKind::capsule) || (point_like && !same_ends) ||
      ((kind == ObstacleKind::point || kind == ObstacleKind::segment) && w.radius_q28 != 0)) {
    return static_cast<void>(count(CellReject::wrong_shape));
  }
  Obstacle<Scalar> o = kind == ObstacleKind::point     ? Obstacle<Scalar>::point(a)
                       : kind == ObstacleKind::sphere  ? Obstacle<Scalar>::sphere(a, radius)
                       : kind == ObstacleKind::segment ? Obstacle<Scalar>::segment(a, b)
                                                       : Obstacle<Scalar>::capsule(a, b, radius);
  o = o.moving_at(v);
  const std::int64_t stamp = static_cast<std::int64_t>(sync_us) + w.offset_us;
  if (stamp < 0 || static_cast<std::uint64_t>(stamp) > cycle * period_us)
    return static_cast<void>(count(CellReject::out_of_range));
  if (!tracks_[idx(w.slot)].update(o, static_cast<std::uint64_t>(stamp)))
    return static_cast<void>(count(CellReject::refused_update));
  if (obstacles_accepted_ < UINT32_MAX) ++obstacles_accepted_;
}

}  // namespace ntoa::app
