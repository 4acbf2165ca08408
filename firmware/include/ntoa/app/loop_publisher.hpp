// SPDX-License-Identifier: Apache-2.0
// ntoa/app/loop_publisher.hpp - what the control loop says of itself: CONTROLLER_STATE (E2E-protected, every
// controller_state_every cycles and on each change of state), its heartbeat (NMT pre-operational while it waits
// for the drives, operational after), one EMCY when a fault latches, and a log line per state transition.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/app/countdown.hpp"
#include "ntoa/app/frame_sender.hpp"
#include "ntoa/app/loop_config.hpp"
#include "ntoa/app/loop_state.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/hal/log_sink.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::app {

// The figures CONTROLLER_STATE carries beside the state and the fault (the rejects summed only when it is sent).
struct PublishedCounts {
  std::uint8_t step_status;
  const RejectCounts& rejects;
  std::uint32_t overruns;
};

class LoopPublisher {
 public:
  // The publishing phases follow the cycle count: due at its multiples of each period.
  void configure(const LoopConfig& config, std::uint64_t cycles) {
    state_.start(cycles, config.controller_state_every);
    heartbeat_.start(cycles, config.heartbeat_every);
  }

  // After the command: CONTROLLER_STATE when due or changed, then the heartbeat when due.
  void publish(FrameSender& out, const LoopStatus& status, LoopState before, const PublishedCounts& counts,
               const LoopConfig& config) {
    if (state_.due(config.controller_state_every) || status.state != before) send_state(out, status, counts);
    if (heartbeat_.due(config.heartbeat_every)) {
      const bool waiting = status.state == LoopState::init || status.state == LoopState::waiting_for_drives;
      const auto nmt = waiting ? protocol::NmtState::pre_operational : protocol::NmtState::operational;
      const std::uint8_t payload[protocol::kHeartbeatBytes] = {static_cast<std::uint8_t>(nmt)};
      out.send(static_cast<std::uint16_t>(protocol::kHeartbeatBase + protocol::kControllerNode), payload,
               sizeof payload, false);
    }
  }

  // The EMCY of a fault that has just latched: the CANopen error code of its class, the reason and the joint.
  static void send_emergency(FrameSender& out, const LoopStatus& status) {
    std::uint16_t code = protocol::kEmcySoftware;
    if (status.fault == FaultReason::joint_stale) code = protocol::kEmcyHeartbeat;
    if (status.fault == FaultReason::bus_off) code = protocol::kEmcyCommunication;
    std::uint8_t payload[protocol::kEmergencyBytes];
    protocol::encode_emergency(code, static_cast<std::uint8_t>(status.fault), status.fault_joint, payload);
    out.send(static_cast<std::uint16_t>(protocol::kEmergencyBase + protocol::kControllerNode), payload, sizeof payload,
             true);
  }

  // "ntoa: operational -> safe_stop (joint_stale, joint 4)", built without printf (small on targets).
  NTOA_NOINLINE static void log_transition(hal::LogSink* log, LoopState before, const LoopStatus& status) {
    if (log == nullptr) return;
    char line[96];
    std::size_t n = 0;
    const auto put = [&](const char* text) {
      while (*text != '\0' && n + 1 < sizeof line) line[n++] = *text++;
    };
    put("ntoa: ");
    put(to_string(before));
    put(" -> ");
    put(to_string(status.state));
    if (status.fault != FaultReason::none) {
      put(" (");
      put(to_string(status.fault));
      if (status.fault_joint > 0) {
        const char joint[] = {',', ' ', 'j', 'o', 'i', 'n', 't', ' ', static_cast<char>('0' + status.fault_joint),
                              '\0'};
        put(joint);
      }
      put(")");
    }
    line[n] = '\0';
    log->write_line(line);
  }

  // Ids the loop itself sends: not unknown when they come back (another controller on the bus).
  static bool is_own_id(std::uint32_t id) { return id == protocol::kControllerStateId; }

 private:
  void send_state(FrameSender& out, const LoopStatus& status, const PublishedCounts& counts) {
    protocol::ControllerStateWire w{};
    w.state = static_cast<std::uint8_t>(status.state);
    w.fault = static_cast<std::uint8_t>(status.fault);
    w.step_status = counts.step_status;
    const std::uint32_t rejects = counts.rejects.total();
    w.rejected_frames = static_cast<std::uint16_t>(rejects > 0xFFFFu ? 0xFFFFu : rejects);
    w.overruns = static_cast<std::uint16_t>(counts.overruns > 0xFFFFu ? 0xFFFFu : counts.overruns);
    std::uint8_t payload[protocol::kControllerStateBytes];
    protocol::encode_controller_state(w, payload);
    state_protector_.protect(payload, sizeof payload);
    out.send(protocol::kControllerStateId, payload, sizeof payload, true);
  }

  protocol::E2eProtector state_protector_{protocol::kControllerStateId};
  Countdown state_{}, heartbeat_{};  // cycles to the next CONTROLLER_STATE and heartbeat
};

}  // namespace ntoa::app
