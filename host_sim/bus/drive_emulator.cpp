// SPDX-License-Identifier: Apache-2.0
// drive_emulator.cpp - one simulated joint drive (drive_emulator.hpp): its NMT states, a JOINT_STATE answer to each
// valid SYNC, E2E-checked velocity commands clamped to the limit and timed out, and the joint's integration.
#include "ntoa/sim/drive_emulator.hpp"

#include <algorithm>
#include <cmath>

namespace ntoa::sim {

DriveEmulator::DriveEmulator(int joint, hal::CanPort& port, double theta0_rad, const DriveConfig& config)
    : joint_(joint),
      port_(port),
      config_(config),
      has_slot_(config.arm_joints >= 1 && config.arm_joints <= protocol::kMaxBusJoints && joint >= 1 &&
                joint <= config.arm_joints),
      theta_(theta0_rad),
      state_protector_(static_cast<std::uint16_t>(protocol::kJointStateBase + joint)) {}

void DriveEmulator::boot() {
  nmt_ = protocol::NmtState::boot_up;
  send_heartbeat();
  nmt_ = protocol::NmtState::pre_operational;
}

void DriveEmulator::poll() {
  hal::CanFrame f;
  while (port_.receive(f) == hal::CanStatus::ok) handle(f);
}

void DriveEmulator::handle(const hal::CanFrame& f) {
  if (f.id == protocol::kNmtId)
    on_nmt(f);
  else if (f.id == protocol::kSyncId)
    on_sync(f);
  else if (f.id == protocol::kJointCommandId)
    on_command(f);
}

void DriveEmulator::on_nmt(const hal::CanFrame& f) {
  if (f.length != protocol::kNmtBytes || (f.data[1] != 0 && f.data[1] != joint_)) return;
  switch (static_cast<protocol::NmtCommand>(f.data[0])) {
    case protocol::NmtCommand::start: nmt_ = protocol::NmtState::operational; break;
    case protocol::NmtCommand::stop: nmt_ = protocol::NmtState::stopped; break;
    case protocol::NmtCommand::enter_pre_operational: nmt_ = protocol::NmtState::pre_operational; break;
    case protocol::NmtCommand::reset_node: boot(); break;
  }
  if (nmt_ != protocol::NmtState::operational) {
    target_ = 0.0;
    following_ = false;
  }
}

template <typename Checker>
bool DriveEmulator::count_e2e(protocol::E2eStatus s, Checker& checker) {
  switch (s) {
    case protocol::E2eStatus::ok: return true;
    case protocol::E2eStatus::ok_some_lost: ++counters_.commands_lost; return true;
    case protocol::E2eStatus::wrong_crc:
    case protocol::E2eStatus::too_short:
    case protocol::E2eStatus::count: ++counters_.wrong_crc; return false;
    case protocol::E2eStatus::repeated: ++counters_.repeated; return false;
    case protocol::E2eStatus::wrong_sequence:
      ++counters_.wrong_sequence;
      checker.resync();
      return false;
  }
  return false;
}

void DriveEmulator::on_sync(const hal::CanFrame& f) {
  if (f.length != protocol::kSyncBytes) return;
  const protocol::E2eStatus s = sync_checker_.check(f.data, f.length);
  if (s == protocol::E2eStatus::ok_some_lost) {
    // A lost SYNC is not a lost command: keep the command statistics honest.
  } else if (!count_e2e(s, sync_checker_)) {
    return;
  }
  ++syncs_;
  sync_cycle_ = f.data[2];
  command_this_period_ = false;  // this period's command comes after its SYNC (a late one does not count)
  if (++syncs_since_command_ > config_.command_timeout_syncs && !timed_out_) {
    timed_out_ = true;  // real drives ramp to standstill when the master goes quiet
    target_ = 0.0;
    following_ = false;
    ++counters_.command_timeouts;
  }
  if (nmt_ == protocol::NmtState::operational) send_state();
  if (syncs_ % config_.heartbeat_every_syncs == 0) send_heartbeat();
}

void DriveEmulator::on_command(const hal::CanFrame& f) {
  const int joints = config_.arm_joints;
  if (!has_slot_) return;
  if (f.length != protocol::joint_command_frame_bytes(joints)) return;
  // Integrity is checked (and counted) in every NMT state, as a drive's diagnostics would; only an
  // operational drive acts on the command.
  if (!count_e2e(command_checker_.check(f.data, protocol::joint_command_bytes(joints)), command_checker_)) return;
  if (nmt_ != protocol::NmtState::operational) return;
  const double v = std::ldexp(static_cast<double>(protocol::joint_command_velocity_q28(f.data, joint_ - 1)),
                              -protocol::kCommandFractionBits);
  target_ = std::clamp(v, -config_.velocity_limit_radps, config_.velocity_limit_radps);
  following_ =
      protocol::joint_command_controller_state(f.data) == static_cast<std::uint8_t>(app::LoopState::operational);
  ++counters_.commands_accepted;
  // The command of this period carries the counter of the SYNC that opened it; a late one still acts.
  command_this_period_ = command_this_period_ || protocol::joint_command_counter(f.data) == sync_cycle_;
  syncs_since_command_ = 0;
  timed_out_ = false;
}

void DriveEmulator::send_state() {
  if (silent_) return;
  std::uint8_t payload[protocol::kJointStateBytes];
  const long velocity_mradps = std::clamp(std::lround(velocity_ * 1e3), -32767L, 32767L);
  protocol::encode_joint_state(
      {std::llround(std::ldexp(theta_, protocol::kPositionFractionBits)), static_cast<std::int16_t>(velocity_mradps)},
      payload);
  state_protector_.protect(payload, sizeof payload,
                           static_cast<std::uint8_t>(sync_cycle_ & 0x0Fu));  // the sample's cycle
  port_.send(
      hal::make_frame(static_cast<std::uint32_t>(protocol::kJointStateBase + joint_), payload, sizeof payload, true));
  ++counters_.syncs_answered;
}

void DriveEmulator::send_heartbeat() {
  if (silent_) return;
  const std::uint8_t payload[protocol::kHeartbeatBytes] = {static_cast<std::uint8_t>(nmt_)};
  port_.send(
      hal::make_frame(static_cast<std::uint32_t>(protocol::kHeartbeatBase + joint_), payload, sizeof payload, false));
}

void DriveEmulator::advance(double dt_s, double disturbance_radps) {
  // The drive's deadline check: a period that ends without a valid command ran on the previous one.
  if (nmt_ == protocol::NmtState::operational && !command_this_period_) ++counters_.commands_missed;
  command_this_period_ = false;
  // The paper's realisation error acts on the velocity the controller asked for, not on a drive at rest.
  const double target = target_ + (following_ ? disturbance_radps : 0.0);
  if (config_.velocity_lag_s <= 0.0) {
    velocity_ = target;
    theta_ += dt_s * target;
    return;
  }
  // v' = (target - v) / tau, exactly over dt: the velocity decays toward the target.
  const double decay = std::exp(-dt_s / config_.velocity_lag_s);
  theta_ += target * dt_s + (velocity_ - target) * config_.velocity_lag_s * (1.0 - decay);
  velocity_ = target + (velocity_ - target) * decay;
}

}  // namespace ntoa::sim
