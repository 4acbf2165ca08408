// SPDX-License-Identifier: Apache-2.0
// ntoa/app/cell_policy.hpp - what the control loop holds the cell's inputs to (cell_inputs.hpp): why a cell
// frame is refused, the verdict the inputs give each cycle, and the policy (timeouts, the reduced speed, the
// limits of a setpoint or an obstacle update, the slots perception reports) with its defaults
// (docs/protocol.md, "The cell's inputs").
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/geometry/obstacle_track.hpp"
#include "ntoa/task/setpoint_interpolator.hpp"

namespace ntoa::app {

// Why a cell frame was refused before it reached the interpolator or a track. stale_sync: the SYNC it
// names (by the low byte of its cycle) is more than kMaxSyncAgeCycles back, or before the loop's first
// cycle: a sender names the latest SYNC it saw, so a frame delayed that long is refused (and one naming a
// SYNC in the future aliases to 256 - k cycles back and is refused too; one delayed by a multiple of 256
// cycles cannot be told apart: the E2E counter's gap check is the guard there); out_of_range: a radius
// below 0 or above kMaxObstacleRadius or a speed above max_obstacle_speed_mps, a lead of 0, a measurement
// time after the cycle it arrives in or before the loop's start; unknown_slot: an obstacle
// index beyond the loop's configured set (perception updates the obstacles configure() gave), or a fixture's
// (a slot outside perceived_slots, when the policy names any); wrong_shape: not a point, segment, sphere or capsule, or
// a point-like shape whose b is not a; refused_update: not newer than the slot's last.
enum class CellReject : std::uint8_t {
  wrong_crc,
  repeated,
  wrong_sequence,
  wrong_length,
  stale_sync,
  out_of_range,
  unknown_slot,
  wrong_shape,
  refused_update,
  count
};
inline constexpr EnumNames<CellReject> kCellRejectNames{{"wrong_crc", "repeated", "wrong_sequence", "wrong_length",
                                                         "stale_sync", "out_of_range", "unknown_slot", "wrong_shape",
                                                         "refused_update"}};
static_assert(names_complete(kCellRejectNames), "every CellReject has a name");
constexpr const char* to_string(CellReject r) { return enum_name(r, kCellRejectNames); }

// What the inputs allow this cycle, worst first in the order the loop acts on them.
enum class CellVerdict : std::uint8_t { go, holding, reduced_speed, setpoint_stale, obstacle_stale, count };
inline constexpr EnumNames<CellVerdict> kCellVerdictNames{
    {"go", "holding", "reduced_speed", "setpoint_stale", "obstacle_stale"}};
static_assert(names_complete(kCellVerdictNames), "every CellVerdict has a name");
constexpr const char* to_string(CellVerdict v) { return enum_name(v, kCellVerdictNames); }

template <typename Scalar>
struct CellPolicy {
  SetpointLimits<Scalar> setpoints;
  std::uint32_t setpoint_timeout_us = 500000;         // past the newest knot this long: SAFE_STOP (T2)
  std::uint32_t obstacle_age_limit_us = 100000;       // an older track: reduced speed, its prediction stops
  std::uint32_t obstacle_timeout_us = 300000;         // an older track: SAFE_STOP
  Scalar reduced_speed_fraction = lit<Scalar>(0.25);  // of every joint's velocity limit, while reduced
  Scalar max_obstacle_speed_mps = lit<Scalar>(5.0);   // faster reported obstacles are refused (out_of_range)
  Scalar max_angular_speed_radps =
      lit<Scalar>(3.0);  // the pose task's knots: a faster omega_d is refused (out_of_range)
  // Past the newest knot the pose task's orientation brakes at this (the normalised curve's own curvature adds
  // up to 4 % at 3 rad/s: orientation_interpolator.hpp).
  Scalar max_angular_acceleration_radps2 = lit<Scalar>(10.0);
  // The slots perception reports (bit k: slot k). Each must be fresh: a perceived slot with no update yet
  // ages from the loop's entry into OPERATIONAL, so a perception that never reports stops the arm too.
  std::uint32_t perceived_slots = 0;

  bool is_valid() const {
    return setpoints.is_valid() && setpoint_timeout_us > 0 && obstacle_age_limit_us > 0 &&
           obstacle_age_limit_us <= obstacle_timeout_us &&
           obstacle_timeout_us <= ObstacleTrack<Scalar>::kMaxPredictionLimitUs && reduced_speed_fraction > Scalar(0) &&
           reduced_speed_fraction <= Scalar(1) && max_obstacle_speed_mps > Scalar(0) &&
           max_angular_speed_radps > Scalar(0) && max_angular_acceleration_radps2 > Scalar(0);
  }
};

}  // namespace ntoa::app
