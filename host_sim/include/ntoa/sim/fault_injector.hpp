// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/fault_injector.hpp - the simulator's hand on the loopback bus. It sees every frame as sent and
//  - injects faults into the cyclic, E2E-protected frames (SYNC, JOINT_STATE, JOINT_COMMAND): drop,
//    corrupt, delay by whole cycles, duplicate, reorder, each with its own probability (seeded, repeatable);
//  - judges every command the controller sends against what the controller could know: a command is
//    unsafe if a velocity exceeds its joint's limit, if it is non-zero while the controller does not say
//    OPERATIONAL, or if it is non-zero while some joint's newest delivered sample is older than the
//    controller's documented tolerance (max_missed_cycles). Ages are in SYNC cycles, so a runner must show
//    the injector every SYNC, state and command frame (on_send), in bus order.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/types.hpp"
#include "ntoa/sim/splitmix64.hpp"

namespace ntoa::sim {

enum class FaultClass : std::uint8_t { drop, corrupt, delay, duplicate, reorder, silence, count };
const char* to_string(FaultClass c);

// The faults applied to the cyclic frames sent since FaultInjector::clear_frame_faults(), by the frame they
// hit, for runners that check detection frame by frame (the soak). A reordered frame is `late` when it went
// out after its receiver read the bus - behind a controller frame for the SYNC and the joint states, behind
// the next SYNC for the command - or has not gone out yet; otherwise it arrived within its cycle.
struct FrameFaults {
  static constexpr FaultClass kNone = FaultClass::count;
  static constexpr std::size_t kMaxJoints = protocol::kMaxBusJoints;
  FaultClass sync = kNone, command = kNone;
  std::array<FaultClass, kMaxJoints> state = none_per_joint();  // state[j]: joint j + 1's JOINT_STATE
  bool sync_late = false, command_late = false;
  std::array<bool, kMaxJoints> state_late{};
  // Faults on joint states that answered an older SYNC (one that arrived late): their sample was stale
  // before the fault; not judged, counted by class.
  std::array<long, static_cast<std::size_t>(FaultClass::count)> on_stale_answers{};

 private:
  static std::array<FaultClass, kMaxJoints> none_per_joint() {
    std::array<FaultClass, kMaxJoints> a{};
    a.fill(kNone);
    return a;
  }
};

// Which frames the per-frame faults act on: every cyclic stream, the drives' (SYNC, JOINT_STATE,
// JOINT_COMMAND) only, or the cell's (TASK_SETPOINT, OBSTACLE_UPDATE) only.
enum class FaultStreams : std::uint8_t { all, drives, cell, count };
inline constexpr EnumNames<FaultStreams> kFaultStreamsNames{{"all", "drives", "cell"}};
static_assert(names_complete(kFaultStreamsNames), "every FaultStreams has a name");
inline const char* to_string(FaultStreams s) { return enum_name(s, kFaultStreamsNames); }

struct FaultSpec {
  double drop = 0, corrupt = 0, delay = 0, duplicate = 0, reorder = 0;  // probability per cyclic frame
  int delay_cycles = 1;                                                 // how late a delayed frame arrives
  std::vector<std::pair<int, double>> silences;                         // (joint 1 .. the arm's joints, from t seconds)
  double planner_silent_from_s = -1, perception_silent_from_s = -1;     // the cell's nodes (< 0: never)
  std::uint64_t seed = 1;
  FaultStreams streams = FaultStreams::all;  // which the probabilities act on
  bool any() const {
    return drop + corrupt + delay + duplicate + reorder > 0 || !silences.empty() || planner_silent_from_s >= 0 ||
           perception_silent_from_s >= 0;
  }
};

class FaultInjector final : public hal::FaultHook {
 public:
  // One velocity limit per joint of the arm (1 .. protocol::kMaxBusJoints joints; std::invalid_argument
  // otherwise): the commands are JOINT_COMMANDs of that many joints.
  FaultInjector(const FaultSpec& spec, int controller_node, const Eigen::VectorXd& velocity_limits_radps,
                int max_missed_cycles);

  hal::FaultAction on_send(int sender, const hal::CanFrame& frame, int& delay_ticks) override;

  // The node the planner and the perception send from (none by default): its TASK_SETPOINT and
  // OBSTACLE_UPDATE frames take the faults too (FaultSpec::streams).
  void set_cell_node(int node) { cell_node_ = node; }
  void count_silence() { ++injected_[static_cast<std::size_t>(FaultClass::silence)]; }
  long injected(FaultClass c) const { return injected_[static_cast<std::size_t>(c)]; }  // on every stream
  long injected_on_cell_streams(FaultClass c) const {
    return cell_injected_[static_cast<std::size_t>(c)];
  }  // of those, the planner's and the perception's
  long injected_total() const;
  long unsafe_commands() const { return unsafe_; }
  long commands_seen() const { return commands_; }
  long nonzero_commands() const { return nonzero_; }
  const FrameFaults& frame_faults() const { return frame_faults_; }
  void clear_frame_faults() { frame_faults_ = FrameFaults{}; }

 private:
  hal::FaultAction draw(bool cyclic);
  hal::FaultAction draw_on_cell_stream(int& delay_ticks);
  long sample_cycle_of(const hal::CanFrame& state_frame) const;
  void note_state_frame(int joint, const hal::CanFrame& frame, hal::FaultAction action);
  void delivered(int joint, long sample_cycle);
  void judge_command(const hal::CanFrame& frame);
  enum class Target : std::uint8_t { none, sync, state, command };
  void record(Target target, int joint, hal::FaultAction action, bool current_sample);
  void release_reordered(bool late);

  FaultSpec spec_;
  int controller_node_;
  int cell_node_ = -1;
  Eigen::VectorXd limits_;
  int joints_;
  int max_missed_;
  SplitMix64 rng_;
  std::array<long, static_cast<std::size_t>(FaultClass::count)> injected_{}, cell_injected_{};
  // The judge's own clock: the SYNC cycles as sent, and per joint the SYNC cycle of the newest sample
  // delivered to the controller so far (a sample's cycle is known when the drive sends it).
  long sync_cycle_ = -1;
  std::array<long, protocol::kMaxBusJoints> newest_{};
  std::array<long, protocol::kMaxBusJoints>
      delayed_{};        // a delayed sample's cycle, delivered at the next bus tick (before the next SYNC); -1: none
  int held_joint_ = -1;  // a state frame held back by a reorder, delivered after the next frame
  long held_cycle_ = -1;
  long unsafe_ = 0, commands_ = 0, nonzero_ = 0;
  FrameFaults frame_faults_{};
  Target held_target_ = Target::none;  // the frame a reorder holds, for frame_faults_
  int held_target_joint_ = -1;
};

}  // namespace ntoa::sim
