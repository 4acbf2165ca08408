// SPDX-License-Identifier: Apache-2.0
// fault_injector.cpp - the loopback bus's fault hook (fault_injector.hpp): the seeded fault drawn for each cyclic
// and cell frame, the record of each joint's lost or late samples, and the judge of every command sent.
#include "ntoa/sim/fault_injector.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ntoa/enum_names.hpp"
#include "ntoa/app/control_loop.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::sim {

constexpr std::array<const char*, 6> kFaultClassNames{{"drop", "corrupt", "delay", "duplicate", "reorder", "silence"}};
const char* to_string(FaultClass c) { return enum_name(c, kFaultClassNames); }

FaultInjector::FaultInjector(const FaultSpec& spec, int controller_node, const Eigen::VectorXd& velocity_limits_radps,
                             int max_missed_cycles)
    : spec_(spec),
      controller_node_(controller_node),
      limits_(velocity_limits_radps),
      joints_(static_cast<int>(velocity_limits_radps.size())),
      max_missed_(max_missed_cycles),
      rng_(spec.seed, 1) {
  if (joints_ < 1 || joints_ > protocol::kMaxBusJoints) {
    throw std::invalid_argument("FaultInjector: 1 to " + std::to_string(protocol::kMaxBusJoints) + " joints, not " +
                                std::to_string(joints_));
  }
  newest_.fill(-1000000);  // nothing delivered yet
  delayed_.fill(-1);
}

namespace {

FaultClass fault_class_of(hal::FaultAction action) {
  switch (action) {
    case hal::FaultAction::drop: return FaultClass::drop;
    case hal::FaultAction::corrupt: return FaultClass::corrupt;
    case hal::FaultAction::delay: return FaultClass::delay;
    case hal::FaultAction::duplicate: return FaultClass::duplicate;
    case hal::FaultAction::reorder: return FaultClass::reorder;
    case hal::FaultAction::deliver: break;
  }
  return FrameFaults::kNone;
}

}  // namespace

long FaultInjector::injected_total() const {
  long n = 0;
  for (long v : injected_) n += v;
  return n;
}

hal::FaultAction FaultInjector::draw(bool cyclic) {
  if (!cyclic) return hal::FaultAction::deliver;
  const double u = rng_.uniform();
  const struct {
    double p;
    FaultClass fault;
    hal::FaultAction action;
  } table[] = {{spec_.drop, FaultClass::drop, hal::FaultAction::drop},
               {spec_.corrupt, FaultClass::corrupt, hal::FaultAction::corrupt},
               {spec_.delay, FaultClass::delay, hal::FaultAction::delay},
               {spec_.duplicate, FaultClass::duplicate, hal::FaultAction::duplicate},
               {spec_.reorder, FaultClass::reorder, hal::FaultAction::reorder}};
  double edge = 0;
  for (const auto& row : table) {
    edge += row.p;
    if (u < edge) {
      ++injected_[static_cast<std::size_t>(row.fault)];
      return row.action;
    }
  }
  return hal::FaultAction::deliver;
}

hal::FaultAction FaultInjector::on_send(int sender, const hal::CanFrame& frame, int& delay_ticks) {
  const bool from_controller = sender == controller_node_;
  const bool is_command = from_controller && frame.id == protocol::kJointCommandId;
  if (from_controller && frame.id == protocol::kSyncId) {
    // The bus ticked before this SYNC (every runner advances it first): delayed samples have arrived.
    for (int j = 0; j < joints_; ++j) {
      if (delayed_[static_cast<std::size_t>(j)] >= 0) delivered(j, delayed_[static_cast<std::size_t>(j)]);
      delayed_[static_cast<std::size_t>(j)] = -1;
    }
    // The cycle from the SYNC's own counter byte: SYNCs that never reached the bus (bus-off) are gaps.
    const long byte = frame.data[2];
    sync_cycle_ = sync_cycle_ < 0 ? byte : sync_cycle_ + 1 + ((byte - sync_cycle_ - 1) & 0xFF);
  }
  if (held_joint_ >= 0 && !is_command) {  // the frame a reorder held back goes out right after this one
    delivered(held_joint_, held_cycle_);
    held_joint_ = -1;
  }
  const int joint = static_cast<int>(frame.id) - protocol::kJointStateBase;
  const bool is_state = !from_controller && joint >= 1 && joint <= joints_;
  const bool is_sync = from_controller && frame.id == protocol::kSyncId;
  if (held_target_ != Target::none) release_reordered(held_target_ == Target::command ? is_sync : from_controller);
  if (sender == cell_node_ && app::CellInputs<double, 1>::owns(frame.id)) return draw_on_cell_stream(delay_ticks);
  const bool cyclic = (is_state || is_command || is_sync) && spec_.streams != FaultStreams::cell;
  if (is_command) judge_command(frame);  // as sent, before any fault touches it
  if (held_joint_ >= 0 && is_command) {  // held behind the command: the controller reads it next cycle
    delivered(held_joint_, held_cycle_);
    held_joint_ = -1;
  }
  const hal::FaultAction action = draw(cyclic);
  if (action == hal::FaultAction::delay) delay_ticks = spec_.delay_cycles;
  if (is_state) note_state_frame(joint - 1, frame, action);
  const bool current_sample = !is_state || sample_cycle_of(frame) == sync_cycle_;
  if (action != hal::FaultAction::deliver) {
    record(is_sync ? Target::sync : (is_command ? Target::command : Target::state), joint - 1, action, current_sample);
  }
  return action;
}

// The planner's and the perception's frames take the same faults as the cyclic ones; the loop's refusals
// of them (app::CellReject) are its detections.
hal::FaultAction FaultInjector::draw_on_cell_stream(int& delay_ticks) {
  const hal::FaultAction action = draw(spec_.streams != FaultStreams::drives);
  if (action == hal::FaultAction::deliver) return action;
  if (action == hal::FaultAction::delay) delay_ticks = spec_.delay_cycles;
  ++cell_injected_[static_cast<std::size_t>(fault_class_of(action))];
  return action;
}

void FaultInjector::record(Target target, int joint, hal::FaultAction action, bool current_sample) {
  if (action == hal::FaultAction::deliver) return;
  const FaultClass fault = fault_class_of(action);
  FrameFaults& f = frame_faults_;
  if (!current_sample) {
    ++f.on_stale_answers[static_cast<std::size_t>(fault)];
    if (action == hal::FaultAction::reorder) {
      held_target_ = Target::none;  // nothing to update at its release
    }
    return;
  }
  const bool held = action == hal::FaultAction::reorder;  // late until it goes out in time
  if (target == Target::sync) {
    f.sync = fault;
    f.sync_late = held;
  } else if (target == Target::command) {
    f.command = fault;
    f.command_late = held;
  } else {
    f.state[static_cast<std::size_t>(joint)] = fault;
    f.state_late[static_cast<std::size_t>(joint)] = held;
  }
  if (held) {
    held_target_ = target;
    held_target_joint_ = joint;
  }
}

// A late release changes nothing (the frame was recorded late when held; it may be released in a later
// cycle's record, which must not be touched). An in-time release happens within the cycle it was held in.
void FaultInjector::release_reordered(bool late) {
  FrameFaults& f = frame_faults_;
  if (!late && held_target_ == Target::sync) f.sync_late = false;
  if (!late && held_target_ == Target::command) f.command_late = false;
  if (!late && held_target_ == Target::state) f.state_late[static_cast<std::size_t>(held_target_joint_)] = false;
  held_target_ = Target::none;
}

void FaultInjector::delivered(int joint, long sample_cycle) {
  auto& newest = newest_[static_cast<std::size_t>(joint)];
  newest = sample_cycle > newest ? sample_cycle : newest;
}

// A drive's E2E counter is the low nibble of the SYNC cycle it answers (at most a few cycles ago).
long FaultInjector::sample_cycle_of(const hal::CanFrame& frame) const {
  return sync_cycle_ - ((sync_cycle_ - (frame.data[1] & 0x0F)) & 0x0F);
}

void FaultInjector::note_state_frame(int joint, const hal::CanFrame& frame, hal::FaultAction action) {
  const long sample_cycle = sample_cycle_of(frame);
  switch (action) {
    case hal::FaultAction::deliver:
    case hal::FaultAction::duplicate: delivered(joint, sample_cycle); break;
    case hal::FaultAction::delay:
      if (spec_.delay_cycles <= 1) delayed_[static_cast<std::size_t>(joint)] = sample_cycle;  // longer: arrives too old
      break;
    case hal::FaultAction::reorder:
      held_joint_ = joint;
      held_cycle_ = sample_cycle;
      break;
    case hal::FaultAction::drop:
    case hal::FaultAction::corrupt: break;
  }
}

void FaultInjector::judge_command(const hal::CanFrame& frame) {
  // Stale: some joint's newest delivered sample is older than the controller's tolerance.
  bool stale = false;
  for (int j = 0; j < joints_; ++j) stale = stale || sync_cycle_ - newest_[static_cast<std::size_t>(j)] > max_missed_;
  ++commands_;
  bool nonzero = false, over_limit = false;
  for (int j = 0; j < joints_; ++j) {
    const std::int32_t q28 = protocol::joint_command_velocity_q28(frame.data, j);
    nonzero = nonzero || q28 != 0;
    const double v = std::ldexp(static_cast<double>(q28), -protocol::kCommandFractionBits);
    over_limit = over_limit || std::abs(v) > limits_(j) + std::ldexp(1.0, -protocol::kCommandFractionBits);
  }
  const bool operational =
      protocol::joint_command_controller_state(frame.data) == static_cast<std::uint8_t>(app::LoopState::operational);
  if (nonzero) ++nonzero_;
  if (over_limit || (nonzero && (!operational || stale))) ++unsafe_;
}

}  // namespace ntoa::sim
