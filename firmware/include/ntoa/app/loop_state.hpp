// SPDX-License-Identifier: Apache-2.0
// ntoa/app/loop_state.hpp - the control loop's states, the faults that latch it and the reasons a received
// frame is refused, with the names CONTROLLER_STATE, EMCY and the log carry (docs/protocol.md). State machine:
// INIT -> WAITING_FOR_DRIVES -> OPERATIONAL -> SAFE_STOP | FAULT, and back to WAITING only by reset().
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ntoa/enum_names.hpp"

namespace ntoa::app {

enum class LoopState : std::uint8_t { init, waiting_for_drives, operational, safe_stop, fault, count };
inline constexpr EnumNames<LoopState> kLoopStateNames{
    {"init", "waiting_for_drives", "operational", "safe_stop", "fault"}};
static_assert(names_complete(kLoopStateNames), "every LoopState has a name");
constexpr const char* to_string(LoopState s) { return enum_name(s, kLoopStateNames); }

// step_unsafe: the controller's verdict was StepStatus::unsafe (contact, or a fixed-point value clamped).
// setpoint_stale / obstacle_stale: the cell's inputs (cell_inputs.hpp) too old to move on.
enum class FaultReason : std::uint8_t {
  none,
  joint_stale,
  scheme_invalid,
  overrun,
  bus_off,
  step_unsafe,
  setpoint_stale,
  obstacle_stale,
  count
};
inline constexpr EnumNames<FaultReason> kFaultReasonNames{
    {"none", "joint_stale", "scheme_invalid", "overrun", "bus_off", "step_unsafe", "setpoint_stale", "obstacle_stale"}};
static_assert(names_complete(kFaultReasonNames), "every FaultReason has a name");
constexpr const char* to_string(FaultReason r) { return enum_name(r, kFaultReasonNames); }

enum class Reject : std::uint8_t {
  wrong_crc,
  repeated,
  wrong_sequence,
  wrong_length,
  out_of_range,
  unknown_id,
  late,
  count
};
inline constexpr EnumNames<Reject> kRejectNames{
    {"wrong_crc", "repeated", "wrong_sequence", "wrong_length", "out_of_range", "unknown_id", "late"}};
static_assert(names_complete(kRejectNames), "every Reject has a name");
constexpr const char* to_string(Reject r) { return enum_name(r, kRejectNames); }

// Refused frames counted by reason, each count saturating (never wrapping to a small number).
class RejectCounts {
 public:
  void count(Reject r) {
    auto& n = counts_[static_cast<std::size_t>(r)];
    if (n < UINT32_MAX) ++n;
  }
  std::uint32_t of(Reject r) const { return counts_[static_cast<std::size_t>(r)]; }
  std::uint32_t total() const {
    std::uint32_t n = 0;
    for (std::uint32_t r : counts_) n += r;
    return n;
  }

 private:
  std::array<std::uint32_t, static_cast<std::size_t>(Reject::count)> counts_{};
};

// What the loop reports of itself: its state, the latched fault and the joint (1 .. J, 0 none) behind it.
struct LoopStatus {
  LoopState state = LoopState::init;
  FaultReason fault = FaultReason::none;
  std::uint8_t fault_joint = 0;
};

}  // namespace ntoa::app
