// SPDX-License-Identifier: Apache-2.0
// ntoa/app/ntoa_fd_link.hpp - the drive-link profile "ntoa-fd" (drive_link.hpp), the default: ntoa's own CAN FD
// frames to J velocity-controlled drives (docs/protocol.md). Each cycle starts with an E2E-protected SYNC
// carrying the cycle counter; every drive answers with its JOINT_STATE (checked and aged by the
// JointStateReceiver); one packed JOINT_COMMAND carries every joint's velocity in Q3.28 rad/s with the loop's
// state; while the loop waits for its drives, NMT "start all nodes" goes out every nmt_start_every cycles.
#pragma once

#include <cstdint>

#include "ntoa/app/countdown.hpp"
#include "ntoa/app/frame_sender.hpp"
#include "ntoa/app/joint_state_receiver.hpp"
#include "ntoa/app/loop_config.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::app {

template <typename Scalar, int J>
class NtoaFdLink {
  static_assert(J >= 1 && J <= protocol::kMaxBusJoints, "the drives are CAN nodes 1 .. 9");

 public:
  static constexpr const char* kProfileName = "ntoa-fd";
  using Receiver = JointStateReceiver<Scalar, J>;

  void configure(const LoopConfig& config, Scalar position_margin_rad) {
    receiver_.configure(config.max_missed_cycles, position_margin_rad);
  }
  void reset(const LoopConfig& config) {
    receiver_.reset(config.max_missed_cycles);
    nmt_.due_now();
  }

  // Phase 1: SYNC, with the low byte of the cycle count.
  void begin_cycle(FrameSender& out, std::uint64_t cycles) {
    std::uint8_t payload[protocol::kSyncBytes];
    protocol::encode_sync(static_cast<std::uint8_t>(cycles & 0xFFu), payload);
    sync_protector_.protect(payload, sizeof payload);
    out.send(protocol::kSyncId, payload, sizeof payload, true);
  }

  // A received frame: true when it is the drives' (a joint state, taken or refused into `rejects`, or an id
  // of this profile's that the loop does not read), false for the loop to judge.
  template <typename Model>
  bool take(const hal::CanFrame& f, std::uint64_t cycles, const Model& model, const LoopConfig& config,
            RejectCounts& rejects) {
    const int j = static_cast<int>(f.id) - protocol::kJointStateBase - 1;
    if (j >= 0 && j < J) {
      receiver_.accept(j, f, cycles, model, config.max_missed_cycles, rejects);
      return true;
    }
    return is_known_id(f.id);
  }

  // The velocity command of this cycle; its alive counter is the low byte of this cycle's SYNC (one command per
  // cycle, so it still advances by one): a drive can tell a command that answers its latest SYNC from a late
  // one (docs/protocol.md).
  NTOA_NOINLINE void send_command(FrameSender& out, const Vector<Scalar, J>& qd_radps, LoopState state,
                                  std::uint64_t cycles) {
    protocol::JointCommandWireOf<J> w{};
    for (int j = 0; j < J; ++j) {
      w.velocity_q28[j] = static_cast<std::int32_t>(
          ScalarTraits<Scalar>::to_binary_fraction(qd_radps(j), protocol::kCommandFractionBits));
    }
    w.controller_state = static_cast<std::uint8_t>(state);
    std::uint8_t payload[protocol::joint_command_bytes(J)];
    protocol::encode_joint_command(w, payload);
    command_protector_.protect(payload, sizeof payload, static_cast<std::uint8_t>(cycles & 0xFFu));
    out.send(protocol::kJointCommandId, payload, sizeof payload, true);
  }

  // After the command: NMT "start all nodes" while waiting for the drives (at once on entering the state).
  void publish(FrameSender& out, bool waiting, bool state_changed, const LoopConfig& config) {
    if (state_changed) nmt_.due_now();
    if (!waiting || !nmt_.due(config.nmt_start_every)) return;
    const std::uint8_t payload[protocol::kNmtBytes] = {static_cast<std::uint8_t>(protocol::NmtCommand::start), 0};
    out.send(protocol::kNmtId, payload, sizeof payload, false);
  }

  Receiver& receiver() { return receiver_; }
  const Receiver& receiver() const { return receiver_; }

 private:
  // Ids of this profile's other than joint states: the nodes' heartbeats and EMCYs, SYNC, NMT and commands
  // (from another master these would be a wiring fault, but not an unknown frame). Not used, not counted.
  static bool is_known_id(std::uint32_t id) {
    const bool heartbeat = id > protocol::kHeartbeatBase && id <= protocol::kHeartbeatBase + protocol::kControllerNode;
    const bool emergency = id > protocol::kEmergencyBase && id <= protocol::kEmergencyBase + protocol::kControllerNode;
    return heartbeat || emergency || id == protocol::kSyncId || id == protocol::kNmtId ||
           id == protocol::kJointCommandId;
  }

  Receiver receiver_{};
  protocol::E2eLongProtector command_protector_{protocol::kJointCommandId};
  protocol::E2eProtector sync_protector_{protocol::kSyncId};
  Countdown nmt_{};  // cycles to the next NMT start
};

}  // namespace ntoa::app
