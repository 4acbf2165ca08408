// SPDX-License-Identifier: Apache-2.0
// ntoa/app/loop_config.hpp - what a control loop is configured with beside the controller: the cycle's timing,
// how old a joint sample may be, how far beyond its limits a reported position may lie, and how often the
// loop publishes. first_invalid_field() names the first field out of range; ControlLoop::configure refuses
// such a configuration (ConfigStatus::invalid_loop_config) before it changes anything.
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/app/cycle_timing.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::app {

// The most cycles a joint sample may wait. A sample's age is read from the 4-bit alive counter, and the E2E
// window (max_missed_cycles + 1 counter steps) must stay below half the counter's range, so that a frame
// that is late is never taken for one that is early.
constexpr int kMaxMissedCyclesLimit = 6;

// The LoopConfig field configure() refused (ConfigStatus::invalid_loop_config), or none.
enum class LoopConfigField : std::uint8_t {
  none,
  period_us,
  budget_us,
  max_consecutive_overruns,
  max_missed_cycles,
  position_margin_rad,
  controller_state_every,
  heartbeat_every,
  nmt_start_every,
  period_us_bus_load,
  period_us_damper,
  count
};
inline constexpr EnumNames<LoopConfigField> kLoopConfigFieldNames{
    {"none", "timing.period_us", "timing.budget_us", "timing.max_consecutive_overruns", "max_missed_cycles",
     "position_margin_rad", "controller_state_every", "heartbeat_every", "nmt_start_every",
     "timing.period_us (shorter than the arm's message table allows within 60 % bus load)",
     "timing.period_us (the damper mode's h xi / (influence_m - safe_m) is above 1: it would overshoot d_s)"}};
static_assert(names_complete(kLoopConfigFieldNames), "every LoopConfigField has a name");
constexpr const char* to_string(LoopConfigField f) { return enum_name(f, kLoopConfigFieldNames); }

// 0 <= v <= pi (NaN refused), by integer compares of the IEEE-754 bits: a non-negative double orders like
// its bit pattern, and a core with a single-precision FPU would otherwise link libgcc's soft-float double
// comparisons (their flash) for this one check.
constexpr bool within_zero_to_pi(double v) {
  const auto bits = __builtin_bit_cast(std::uint64_t, v);
  constexpr std::uint64_t kNegativeZero = std::uint64_t{1} << 63;
  return bits == kNegativeZero || bits <= __builtin_bit_cast(std::uint64_t, 3.14159265358979323846);
}

struct LoopConfig {                  // (members widest first: no padding)
  double position_margin_rad = 0.1;  // accepted beyond the joint limits before a frame counts as out of range
  TimingConfig timing{};             // period, compute budget, overrun threshold
  // Publishing periods, no shorter than the message table budgets (protocol/messages.hpp: the bus load).
  int controller_state_every =
      protocol::kControllerStateEveryCycles;  // cycles between CONTROLLER_STATE frames (also on each change)
  int heartbeat_every = protocol::kHeartbeatEveryCycles;  // cycles between heartbeats
  int nmt_start_every =
      protocol::kNmtStartEveryCycles;  // while waiting for drives: cycles between NMT "start all nodes"
  int max_missed_cycles = 1;           // a joint's newest sample may be this many cycles old (bridged by prediction);
                                       // 0 .. kMaxMissedCyclesLimit, and the E2E checkers accept max_missed_cycles
                                       // lost frames in a row: one setting for both

  // The first field out of its range, or none: a period and a budget > 0 (a budget beyond the period never
  // trips: a configuration that measures), at least one overrun before a trip, the sample age within its
  // limit, a margin in [0, pi] rad, and publishing periods no shorter than the message table budgets.
  constexpr LoopConfigField first_invalid_field() const {
    if (timing.period_us == 0) return LoopConfigField::period_us;
    if (timing.budget_us == 0) return LoopConfigField::budget_us;
    if (timing.max_consecutive_overruns < 1) return LoopConfigField::max_consecutive_overruns;
    if (max_missed_cycles < 0 || max_missed_cycles > kMaxMissedCyclesLimit) return LoopConfigField::max_missed_cycles;
    if (!within_zero_to_pi(position_margin_rad)) return LoopConfigField::position_margin_rad;
    if (controller_state_every < protocol::kControllerStateEveryCycles) return LoopConfigField::controller_state_every;
    if (heartbeat_every < protocol::kHeartbeatEveryCycles) return LoopConfigField::heartbeat_every;
    if (nmt_start_every < protocol::kNmtStartEveryCycles) return LoopConfigField::nmt_start_every;
    return LoopConfigField::none;
  }
};

// The field a loop of this configuration refuses: the first out of range, a period shorter than the bus
// allows (min_period_us), a period at which the damper mode's h xi / (d_i' - d_s) passes 1 (clearance_margin.hpp's
// premise; only for a controller that compiles the damper in), or none.
template <bool HasDamper, typename Scalar>
LoopConfigField loop_refusal(const SchemeParams<Scalar>& params, const LoopConfig& config,
                             std::uint32_t min_period_us) {
  const LoopConfigField f = config.first_invalid_field();
  if (f != LoopConfigField::none) return f;
  if (config.timing.period_us < min_period_us) return LoopConfigField::period_us_bus_load;
  if (HasDamper && params.uses_damper() && params.damper.is_valid() &&
      damper_gain_per_period(params.damper, seconds_of_us<Scalar>(config.timing.period_us)) > Scalar(1)) {
    return LoopConfigField::period_us_damper;
  }
  return LoopConfigField::none;
}

}  // namespace ntoa::app
