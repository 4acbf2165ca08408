// SPDX-License-Identifier: Apache-2.0
// ntoa/app/joint_state_receiver.hpp - the joint states of J drives as the control loop takes them: each frame
// checked (length, E2E, position within the joint's limits and a margin, age), the newest sample per joint
// kept with its age in cycles, and the positions the step uses predicted from it. Each drive's E2E counter
// is the low nibble of the SYNC cycle it answered, so every sample has an age: 0 = taken at this cycle's
// SYNC; held samples grow one cycle older per cycle. No heap; bounded work per frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "ntoa/app/loop_config.hpp"
#include "ntoa/app/loop_state.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/scalar/scalar_traits.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa::app {

template <typename Scalar, int J>
class JointStateReceiver {
 public:
  // E2E tolerates as many lost frames in a row as a sample may be old (counter delta max_missed + 1); the
  // freshness count decides the rest.
  void configure(int max_missed_cycles, Scalar position_margin_rad) {
    checkers_ = make_checkers(static_cast<std::uint8_t>(max_missed_cycles + 1), std::make_index_sequence<J>{});
    position_margin_rad_ = position_margin_rad;  // once in the controller's scalar: no double arithmetic per frame
  }
  // Nothing fresh: every checker resynchronises, every sample is older than the tolerance.
  void reset(int max_missed_cycles) {
    for (int j = 0; j < J; ++j) {
      checkers_[idx(j)].resync();
      sample_age_[idx(j)] = static_cast<std::int16_t>(max_missed_cycles + 1);
    }
  }
  // At the start of phase 2: every held sample one cycle older.
  void age() {
    for (int j = 0; j < J; ++j) {
      if (sample_age_[idx(j)] < kAgeCap) ++sample_age_[idx(j)];
    }
  }
  // Joint j's (0-based) state frame at the loop's cycle count: refused (counted in `rejects`) or, if newer
  // than the sample held, taken.
  template <typename Model>
  void accept(int j, const hal::CanFrame& f, std::uint64_t cycles, const Model& model, int max_missed_cycles,
              RejectCounts& rejects) {
    if (f.length != protocol::kJointStateBytes) return rejects.count(Reject::wrong_length);
    if (const Reject r = check_e2e(j, f); r != Reject::count) return rejects.count(r);
    std::uint8_t payload[protocol::kJointStateBytes];
    for (std::size_t i = 0; i < protocol::kJointStateBytes; ++i) payload[i] = f.data[i];
    const protocol::JointStateWire w = protocol::decode_joint_state(payload);
    const Scalar position = ScalarTraits<Scalar>::from_binary_fraction(w.position_q32, protocol::kPositionFractionBits);
    if (position < model.joint_min_rad(j) - position_margin_rad_ ||
        position > model.joint_max_rad(j) + position_margin_rad_) {
      return rejects.count(Reject::out_of_range);
    }
    const int age_cycles = (static_cast<int>(cycles & 0x0Fu) - static_cast<int>(f.data[1] & 0x0Fu)) & 0x0F;
    if (age_cycles > max_missed_cycles) return rejects.count(Reject::late);  // a sample too old to use (or a replay)
    if (age_cycles > sample_age_[idx(j)]) return;                            // older than the one held
    sample_position_(j) = position;
    sample_age_[idx(j)] = static_cast<std::int16_t>(age_cycles);
  }
  // Joint-cycles bridged by prediction or stale, counted once per operational cycle.
  void count_stale() {
    for (int j = 0; j < J; ++j) {
      if (sample_age_[idx(j)] > 0 && stale_joint_cycles_ < UINT32_MAX) ++stale_joint_cycles_;
    }
  }
  bool all_fresh() const {
    bool fresh = true;
    for (int j = 0; j < J; ++j) fresh = fresh && sample_age_[idx(j)] == 0;
    return fresh;
  }
  // The first joint (1-based) whose newest sample is older than the tolerance, or 0.
  int first_stale_joint(int max_missed_cycles) const {
    for (int j = 0; j < J; ++j) {
      if (sample_age_[idx(j)] > max_missed_cycles) return j + 1;
    }
    return 0;
  }
  // The joint positions the step uses: a sample taken at this cycle's SYNC as it is; an older one (within
  // the tolerance) advanced by the velocity commanded since (what an ideal velocity-controlled drive did
  // meanwhile), not held, which would feed the sample's age as delay into the loop.
  // cppcheck-suppress constParameter ; theta_rad is written, through Eigen's operator()
  void predict(Vector<Scalar, J>& theta_rad, const Vector<Scalar, J>& last_command, Scalar dt_s,
               int max_missed_cycles) const {
    for (int j = 0; j < J; ++j) {
      theta_rad(j) = sample_position_(j);
      for (int k = 0; k < sample_age_[idx(j)] && k < max_missed_cycles; ++k) theta_rad(j) += dt_s * last_command(j);
    }
  }
  int sample_age(int joint) const { return sample_age_[idx(joint)]; }
  std::uint32_t stale_joint_cycles() const { return stale_joint_cycles_; }

 private:
  static constexpr int kAgeCap = 1000;
  static constexpr std::size_t idx(int j) { return static_cast<std::size_t>(j); }

  // The E2E verdict as a refusal, or Reject::count when the frame passes.
  Reject check_e2e(int j, const hal::CanFrame& f) {
    switch (checkers_[idx(j)].check(f.data, f.length)) {
      case protocol::E2eStatus::ok:
      case protocol::E2eStatus::ok_some_lost: return Reject::count;
      case protocol::E2eStatus::wrong_crc: return Reject::wrong_crc;
      case protocol::E2eStatus::repeated: return Reject::repeated;
      case protocol::E2eStatus::wrong_sequence:
        // After a gap the counter has jumped: resynchronise so the drive can come back; freshness
        // counting, not the E2E counter, decides whether the gap was too long.
        checkers_[idx(j)].resync();
        return Reject::wrong_sequence;
      case protocol::E2eStatus::too_short:
      case protocol::E2eStatus::count: return Reject::wrong_length;
    }
    return Reject::wrong_length;  // (every status is a case above)
  }

  // The data ids' CRC registers are constant expressions: no CRC is run to build the checkers (each would be
  // a call in flash).
  template <std::size_t... Joint>
  static std::array<protocol::E2eChecker, J> make_checkers(std::uint8_t max_delta, std::index_sequence<Joint...>) {
    constexpr std::uint8_t kRegisters[] = {
        protocol::e2e_id_register(static_cast<std::uint16_t>(protocol::kJointStateBase + 1 + Joint))...};
    return {{protocol::E2eChecker::from_id_register(kRegisters[Joint], max_delta)...}};
  }

  // (widest first, the ages in 16 bits: no padding in the loop's RAM)
  Vector<Scalar, J> sample_position_ = Vector<Scalar, J>::Zero();  // each joint's newest sample
  Scalar position_margin_rad_{};  // positions accepted within [min - margin, max + margin]
  std::uint32_t stale_joint_cycles_ = 0;
  std::array<std::int16_t, J> sample_age_{};  // cycles since that sample, at most kAgeCap
  std::array<protocol::E2eChecker, J> checkers_ =
      make_checkers(static_cast<std::uint8_t>(LoopConfig{}.max_missed_cycles + 1), std::make_index_sequence<J>{});
};

}  // namespace ntoa::app
