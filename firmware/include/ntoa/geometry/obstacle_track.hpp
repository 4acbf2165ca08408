// SPDX-License-Identifier: Apache-2.0
// ntoa/geometry/obstacle_track.hpp - one obstacle as a perception system reports it: the latest
// update, measured at a time stamp, predicted between updates at its own velocity (Obstacle::velocity_mps,
// a constant-velocity model: the damper's rate term and margin assume the same, docs/math.md) for at most
// `max_prediction_us`. Beyond that the prediction stops where it got to and the track is stale: what the
// control loop does then is its policy (reduced speed, then SAFE_STOP).
#pragma once

#include <cstdint>

#include "ntoa/geometry/obstacle.hpp"

namespace ntoa {

template <typename Scalar>
class ObstacleTrack {
 public:
  static constexpr std::uint32_t kMaxPredictionLimitUs = 10000000;  // 10 s: a longer setting is taken as 10 s

  ObstacleTrack() : max_prediction_us_(0) {}
  explicit ObstacleTrack(std::uint32_t max_prediction_us)
      : max_prediction_us_(max_prediction_us < kMaxPredictionLimitUs ? max_prediction_us : kMaxPredictionLimitUs) {}

  // False (nothing changed) for a malformed obstacle or a stamp not newer than the last update's.
  bool update(const Obstacle<Scalar>& obstacle, std::uint64_t stamp_us) {
    if (!obstacle.is_valid() || (has_update_ && stamp_us <= stamp_us_)) return false;
    last_ = obstacle;
    stamp_us_ = stamp_us;
    has_update_ = true;
    return true;
  }

  bool has_update() const { return has_update_; }
  // Time since the last update's stamp (0 before it, and for a stamp in the future).
  std::uint64_t age_us(std::uint64_t now_us) const {
    return has_update_ && now_us > stamp_us_ ? now_us - stamp_us_ : 0;
  }
  // No update yet, or the last one older than the prediction may run.
  bool stale(std::uint64_t now_us) const { return !has_update_ || age_us(now_us) > max_prediction_us_; }

  // The obstacle at now_us: the last update moved by v * age, the age capped at max_prediction_us.
  Obstacle<Scalar> at(std::uint64_t now_us) const {
    const std::uint64_t age = age_us(now_us);
    const std::uint64_t capped = age < max_prediction_us_ ? age : max_prediction_us_;
    if (capped == 0 || !last_.is_moving()) return last_;
    return last_.translated(seconds_of_us<Scalar>(capped) * last_.velocity_mps);
  }

 private:
  Obstacle<Scalar> last_{};
  std::uint64_t stamp_us_ = 0;
  std::uint32_t max_prediction_us_;
  bool has_update_ = false;
};

}  // namespace ntoa
