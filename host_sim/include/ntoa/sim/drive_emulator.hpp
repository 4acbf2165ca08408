// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/drive_emulator.hpp - one simulated joint drive on the CAN bus, as the firmware sees a real one:
// a CANopen-like node (NMT: boot-up -> pre-operational -> operational / stopped) that, while operational,
// answers every valid SYNC with its JOINT_STATE, follows the E2E-checked velocity command (clamped to its
// limit), and stops by itself when valid commands stop coming (timeout in SYNC periods). Its joint is a
// velocity-controlled axis: an ideal integrator, or with a first-order velocity lag of time constant tau
// (integrated exactly over each period), plus the simulator's injected velocity disturbance.
#pragma once

#include <cstdint>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::sim {

struct DriveConfig {
  double velocity_lag_s = 0.0;    // first-order lag of the velocity loop; 0 = ideal
  int command_timeout_syncs = 3;  // SYNC periods without a valid command before the drive stops itself
  int heartbeat_every_syncs = 100;
  double velocity_limit_radps = 1e9;
  int arm_joints = protocol::kJoints;  // the joints JOINT_COMMAND carries (1 .. protocol::kMaxBusJoints)
};

struct DriveCounters {
  long commands_accepted = 0;
  long commands_lost = 0;  // counter gaps bridged by E2E (ok_some_lost)
  long wrong_crc = 0;      // command or SYNC frames failing their CRC
  long repeated = 0;
  long wrong_sequence = 0;
  long command_timeouts = 0;  // episodes of stopping because commands stopped
  long commands_missed = 0;   // periods (advance() while operational) that ended without this period's command
  long syncs_answered = 0;

  DriveCounters& operator+=(const DriveCounters& o) {
    commands_accepted += o.commands_accepted;
    commands_lost += o.commands_lost;
    wrong_crc += o.wrong_crc;
    repeated += o.repeated;
    wrong_sequence += o.wrong_sequence;
    command_timeouts += o.command_timeouts;
    commands_missed += o.commands_missed;
    syncs_answered += o.syncs_answered;
    return *this;
  }
};

class DriveEmulator {
 public:
  // joint: 1 .. config.arm_joints; a drive configured outside those ranges never follows a command.
  DriveEmulator(int joint, hal::CanPort& port, double theta0_rad, const DriveConfig& config);

  void boot();                          // sends the boot-up heartbeat; the drive is then pre-operational
  void poll();                          // handles every frame waiting on its port: NMT, SYNC (answered), JOINT_COMMAND
  void handle(const hal::CanFrame& f);  // one frame, for runners that share one port among the drives
  void advance(double dt_s, double disturbance_radps);  // the axis moves for dt_s

  void set_silent(bool silent) { silent_ = silent; }  // fault injection: the drive stops transmitting
  double position_rad() const { return theta_; }
  double velocity_rad_s() const { return velocity_; }
  protocol::NmtState nmt_state() const { return nmt_; }
  const DriveCounters& counters() const { return counters_; }

 private:
  void on_nmt(const hal::CanFrame& f);
  void on_sync(const hal::CanFrame& f);
  void on_command(const hal::CanFrame& f);
  void send_state();
  void send_heartbeat();
  template <typename Checker>
  bool count_e2e(protocol::E2eStatus s, Checker& checker);

  int joint_;  // 1 .. config_.arm_joints
  hal::CanPort& port_;
  DriveConfig config_;
  bool has_slot_;  // joint_ is one of the config_.arm_joints (1 .. protocol::kMaxBusJoints) a command carries
  double theta_;
  double velocity_ = 0.0;  // actual (after the lag)
  double target_ = 0.0;    // commanded
  protocol::NmtState nmt_ = protocol::NmtState::boot_up;
  protocol::E2eChecker sync_checker_{protocol::kSyncId, 2};
  protocol::E2eLongChecker command_checker_{protocol::kJointCommandId, 2};
  protocol::E2eProtector state_protector_;
  int syncs_since_command_ = 0;
  long syncs_ = 0;
  std::uint8_t sync_cycle_ = 0;  // of the SYNC being answered: its low nibble is the state's E2E counter
  bool timed_out_ = false;
  bool following_ = false;  // the last valid command came from an OPERATIONAL controller
  bool silent_ = false;
  bool command_this_period_ = false;  // a valid command answering the latest SYNC arrived since it
  DriveCounters counters_{};
};

}  // namespace ntoa::sim
