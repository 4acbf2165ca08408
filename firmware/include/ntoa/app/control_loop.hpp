// ntoa/app/control_loop.hpp - the firmware's control-loop application: every cycle it reads and validates
// the drives' state frames (E2E, length, range, freshness), runs the scheme of eq. (6) on validated joint
// positions only, and sends the packed velocity command and a SYNC. State machine:
//   INIT -> WAITING_FOR_DRIVES -> OPERATIONAL -> SAFE_STOP | FAULT, and back to WAITING only by reset().
// Outside OPERATIONAL every command is exactly zero. Faults latch with a reason; rejected frames are
// counted by reason; compute time is measured through the HAL clock against a budget.
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::app {

enum class LoopState : std::uint8_t { init, waiting_for_drives, operational, safe_stop, fault };
enum class FaultReason : std::uint8_t { none, joint_stale, scheme_invalid, overrun, bus_off };
enum class Reject : std::uint8_t { wrong_crc, repeated, wrong_sequence, wrong_length, out_of_range, unknown_id, count };

struct LoopConfig {
  int max_missed_cycles = 1;       // a joint may miss this many cycles in a row (bridged with its last value)
  std::uint32_t budget_us = 500;   // compute-time budget per cycle
  int max_consecutive_overruns = 3;
  double position_margin_rad = 0.1;  // accepted beyond the joint limits before a frame counts as out of range
};

template <typename Scalar, int Links, int MaxObstacles>
class ControlLoop {
  static constexpr int J = protocol::kJoints;

 public:
  using Controller = NtoaController<Scalar, J, Links, MaxObstacles>;

  ControlLoop(hal::CanPort& port, hal::Clock& clock) : port_(port), clock_(clock) {}

  ConfigStatus configure(const typename Controller::Model& model, const SchemeParams<Scalar>& params,
                         const typename Controller::Obstacles& obstacles, const LoopConfig& config) {
    const ConfigStatus s = controller_.configure(model, params, obstacles);
    if (s != ConfigStatus::ok) return s;
    config_ = config;
    reset();
    return s;
  }

  // The explicit reset command: clears a latched fault and waits for every drive again.
  void reset() {
    state_ = controller_.configured() ? LoopState::waiting_for_drives : LoopState::init;
    fault_ = FaultReason::none;
    consecutive_overruns_ = 0;
    for (int j = 0; j < J; ++j) {
      checkers_[static_cast<std::size_t>(j)].resync();
      missed_[static_cast<std::size_t>(j)] = config_.max_missed_cycles + 1;  // nothing fresh yet
    }
  }

  // One control cycle with the desired end-effector position and velocity for this instant.
  void cycle(const Vector3<Scalar>& desired_position_m, const Vector3<Scalar>& desired_velocity_mps, Scalar dt_s) {
    const std::uint64_t start = clock_.now_us();
    receive_states();
    update_state_machine();
    Vector<Scalar, J> command = Vector<Scalar, J>::Zero();
    if (state_ == LoopState::operational) {
      last_result_ = controller_.step({theta_, desired_position_m, desired_velocity_mps, Vector3<Scalar>::Zero()}, dt_s);
      if (last_result_.status == StepStatus::invalid_input) latch(LoopState::fault, FaultReason::scheme_invalid);
      else command = last_result_.qd_radps;
    }
    if (state_ != LoopState::operational) command.setZero();
    send_command(command);
    send_sync();
    account_time(clock_.now_us() - start);
    ++cycles_;
  }

  LoopState state() const { return state_; }
  FaultReason fault() const { return fault_; }
  std::uint32_t rejected(Reject r) const { return rejected_[static_cast<std::size_t>(r)]; }
  std::uint32_t overruns() const { return overruns_; }
  std::uint32_t worst_compute_us() const { return worst_compute_us_; }
  std::uint64_t cycles() const { return cycles_; }
  const StepResult<Scalar, J>& last_result() const { return last_result_; }
  const Vector<Scalar, J>& last_command() const { return last_command_; }

 private:
  void latch(LoopState s, FaultReason reason) {
    state_ = s;
    if (fault_ == FaultReason::none) fault_ = reason;
  }

  void receive_states() {
    for (int j = 0; j < J; ++j) fresh_[static_cast<std::size_t>(j)] = false;
    hal::CanFrame f;
    // Bounded: at most the receive queue's worth of frames per cycle.
    for (int n = 0; n < kMaxFramesPerCycle && port_.receive(f) == hal::CanStatus::ok; ++n) accept(f);
    for (int j = 0; j < J; ++j) {
      auto& missed = missed_[static_cast<std::size_t>(j)];
      missed = fresh_[static_cast<std::size_t>(j)] ? 0 : (missed < 1000 ? missed + 1 : missed);
    }
  }

  void accept(const hal::CanFrame& f) {
    const int j = static_cast<int>(f.id) - protocol::kJointStateBase - 1;
    if (j < 0 || j >= J) return count(Reject::unknown_id);
    if (f.length != protocol::kJointStateBytes) return count(Reject::wrong_length);
    switch (checkers_[static_cast<std::size_t>(j)].check(f.data, f.length)) {
      case protocol::E2eStatus::ok:
      case protocol::E2eStatus::ok_some_lost: break;
      case protocol::E2eStatus::wrong_crc: return count(Reject::wrong_crc);
      case protocol::E2eStatus::repeated: return count(Reject::repeated);
      case protocol::E2eStatus::wrong_sequence:
        // After a gap the counter has jumped: resynchronise so the drive can come back; freshness
        // counting, not the E2E counter, decides whether the gap was too long.
        checkers_[static_cast<std::size_t>(j)].resync();
        return count(Reject::wrong_sequence);
      case protocol::E2eStatus::too_short: return count(Reject::wrong_length);
    }
    std::uint8_t payload[protocol::kJointStateBytes];
    for (std::size_t i = 0; i < protocol::kJointStateBytes; ++i) payload[i] = f.data[i];
    const protocol::JointStateWire w = protocol::decode_joint_state(payload);
    // Exact conversion: an integer divided by an integer (no rounded 1e-6 constant).
    const Scalar position = Scalar(static_cast<int>(w.position_urad)) / Scalar(1000000);
    const auto& m = controller_.model();
    const Scalar margin = lit<Scalar>(config_.position_margin_rad);
    if (position < m.joint_min_rad(j) - margin || position > m.joint_max_rad(j) + margin) return count(Reject::out_of_range);
    theta_(j) = position;
    fresh_[static_cast<std::size_t>(j)] = true;
  }

  void count(Reject r) { ++rejected_[static_cast<std::size_t>(r)]; }

  void update_state_machine() {
    if (port_.bus_state() == hal::BusState::bus_off && (state_ == LoopState::operational || state_ == LoopState::waiting_for_drives)) {
      return latch(LoopState::fault, FaultReason::bus_off);
    }
    bool all_fresh = true, any_stale = false;
    for (int j = 0; j < J; ++j) {
      all_fresh = all_fresh && missed_[static_cast<std::size_t>(j)] == 0;
      any_stale = any_stale || missed_[static_cast<std::size_t>(j)] > config_.max_missed_cycles;
    }
    if (state_ == LoopState::waiting_for_drives && all_fresh) {
      controller_.reset();
      state_ = LoopState::operational;
    } else if (state_ == LoopState::operational && any_stale) {
      latch(LoopState::safe_stop, FaultReason::joint_stale);
    }
  }

  void send_command(const Vector<Scalar, J>& qd) {
    protocol::JointCommandWire w{};
    for (int j = 0; j < J; ++j) {
      w.velocity_uradps[j] = static_cast<std::int32_t>(ScalarTraits<Scalar>::round_to_int(qd(j) * Scalar(1000000)));
    }
    w.controller_state = static_cast<std::uint8_t>(state_);
    std::uint8_t payload[protocol::kJointCommandBytes];
    protocol::encode_joint_command(w, payload);
    command_protector_.protect(payload, sizeof payload);
    send(protocol::kJointCommandId, payload, sizeof payload);
    last_command_ = qd;
  }

  void send_sync() {
    std::uint8_t payload[protocol::kSyncBytes];
    protocol::encode_sync(static_cast<std::uint8_t>(cycles_ & 0xFFu), payload);
    sync_protector_.protect(payload, sizeof payload);
    send(protocol::kSyncId, payload, sizeof payload);
  }

  void send(std::uint16_t id, const std::uint8_t* payload, std::size_t length) {
    hal::CanFrame f;
    f.id = id;
    f.fd = true;
    f.length = static_cast<std::uint8_t>(length);
    for (std::size_t i = 0; i < length; ++i) f.data[i] = payload[i];
    if (port_.send(f) != hal::CanStatus::ok) ++send_failures_;
  }

  void account_time(std::uint64_t elapsed_us) {
    const auto us = static_cast<std::uint32_t>(elapsed_us > 0xFFFFFFFFu ? 0xFFFFFFFFu : elapsed_us);
    if (us > worst_compute_us_) worst_compute_us_ = us;
    if (us > config_.budget_us) {
      ++overruns_;
      if (++consecutive_overruns_ >= config_.max_consecutive_overruns && state_ == LoopState::operational) {
        latch(LoopState::safe_stop, FaultReason::overrun);
      }
    } else {
      consecutive_overruns_ = 0;
    }
  }

  static constexpr int kMaxFramesPerCycle = 64;

  hal::CanPort& port_;
  hal::Clock& clock_;
  Controller controller_{};
  LoopConfig config_{};
  LoopState state_ = LoopState::init;
  FaultReason fault_ = FaultReason::none;
  std::array<protocol::E2eChecker, J> checkers_ = make_checkers();
  protocol::E2eProtector command_protector_{protocol::kJointCommandId};
  protocol::E2eProtector sync_protector_{protocol::kSyncId};
  std::array<int, J> missed_{};
  std::array<bool, J> fresh_{};
  Vector<Scalar, J> theta_ = Vector<Scalar, J>::Zero();
  Vector<Scalar, J> last_command_ = Vector<Scalar, J>::Zero();
  StepResult<Scalar, J> last_result_{};
  std::array<std::uint32_t, static_cast<std::size_t>(Reject::count)> rejected_{};
  std::uint32_t overruns_ = 0, worst_compute_us_ = 0, send_failures_ = 0;
  int consecutive_overruns_ = 0;
  std::uint64_t cycles_ = 0;

  // One lost frame in a row is tolerated by E2E (max delta 2); the freshness count decides the rest.
  static std::array<protocol::E2eChecker, J> make_checkers() {
    return {{protocol::E2eChecker(protocol::kJointStateBase + 1, 2), protocol::E2eChecker(protocol::kJointStateBase + 2, 2),
             protocol::E2eChecker(protocol::kJointStateBase + 3, 2), protocol::E2eChecker(protocol::kJointStateBase + 4, 2),
             protocol::E2eChecker(protocol::kJointStateBase + 5, 2), protocol::E2eChecker(protocol::kJointStateBase + 6, 2),
             protocol::E2eChecker(protocol::kJointStateBase + 7, 2)}};
  }
};

}  // namespace ntoa::app
