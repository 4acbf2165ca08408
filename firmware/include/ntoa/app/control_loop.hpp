// ntoa/app/control_loop.hpp - the firmware's control-loop application. A cycle has two phases, as on a
// CANopen SYNC-driven bus:
//   begin_cycle():  sends SYNC (E2E, with the cycle counter); every drive samples and sends its state;
//   finish_cycle(): reads and validates the state frames (known id, length, E2E, range, freshness), runs the
//                   scheme of eq. (6) on validated joint positions only, saturates, sends the packed
//                   velocity command, and publishes controller state, heartbeat, NMT and EMCY.
// The task is the tool's position (m = 3, the paper's) or its full pose (m = 6): the cycle's TaskReference
// (task_reference.hpp) carries r_d, r_d_dot and, for the pose task, q_d and omega_d.
// State machine: INIT -> WAITING_FOR_DRIVES -> OPERATIONAL -> SAFE_STOP | FAULT, and back to WAITING only
// by reset(). Outside OPERATIONAL every command is exactly zero. Faults latch with a reason (sent once as
// EMCY, then in every CONTROLLER_STATE); rejected frames are counted by reason; compute time and lateness
// are measured through the HAL clock (cycle_timing.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "ntoa/enum_names.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/app/cell_inputs.hpp"
#include "ntoa/app/cycle_timing.hpp"
#include "ntoa/app/task_reference.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/control/saturation.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/hal/log_sink.hpp"
#include "ntoa/hal/watchdog.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::app {

enum class LoopState : std::uint8_t { init, waiting_for_drives, operational, safe_stop, fault };
// step_unsafe: the controller's verdict was StepStatus::unsafe (contact, or a fixed-point value clamped).
// setpoint_stale / obstacle_stale: the cell's inputs (cell_inputs.hpp) too old to move on.
enum class FaultReason : std::uint8_t { none, joint_stale, scheme_invalid, overrun, bus_off, step_unsafe, setpoint_stale, obstacle_stale };
enum class Reject : std::uint8_t { wrong_crc, repeated, wrong_sequence, wrong_length, out_of_range, unknown_id, late, count };

// The most cycles a joint sample may wait. A sample's age is read from the 4-bit alive counter, and the E2E
// window (max_missed_cycles + 1 counter steps) must stay below half the counter's range, so that a frame
// that is late is never taken for one that is early.
constexpr int kMaxMissedCyclesLimit = 6;

// The LoopConfig field configure() refused (ConfigStatus::invalid_loop_config), or none.
enum class LoopConfigField : std::uint8_t {
  none, period_us, budget_us, max_consecutive_overruns, max_missed_cycles, position_margin_rad, controller_state_every,
  heartbeat_every, nmt_start_every, period_us_bus_load, period_us_damper
};
inline constexpr std::array<const char*, 11> kLoopConfigFieldNames{
    {"none", "timing.period_us", "timing.budget_us", "timing.max_consecutive_overruns", "max_missed_cycles",
     "position_margin_rad", "controller_state_every", "heartbeat_every", "nmt_start_every",
     "timing.period_us (shorter than the arm's message table allows within 60 % bus load)",
     "timing.period_us (the damper mode's h xi / (influence_m - safe_m) is above 1: it would overshoot d_s)"}};
constexpr const char* to_string(LoopConfigField f) { return enum_name(f, kLoopConfigFieldNames); }

// 0 <= v <= pi (NaN refused), by integer compares of the IEEE-754 bits: a non-negative double orders like
// its bit pattern, and a core with a single-precision FPU would otherwise link libgcc's soft-float double
// comparisons (1 KiB of flash) for this one check.
constexpr bool within_zero_to_pi(double v) {
  const auto bits = __builtin_bit_cast(std::uint64_t, v);
  constexpr std::uint64_t kNegativeZero = std::uint64_t{1} << 63;
  return bits == kNegativeZero || bits <= __builtin_bit_cast(std::uint64_t, 3.14159265358979323846);
}

struct LoopConfig {  // (members widest first: no padding)
  double position_margin_rad = 0.1;    // accepted beyond the joint limits before a frame counts as out of range
  TimingConfig timing{};               // period, compute budget, overrun threshold
  // Publishing periods, no shorter than the message table budgets (protocol/messages.hpp: the bus load).
  int controller_state_every = protocol::kControllerStateEveryCycles;  // cycles between CONTROLLER_STATE frames (also on each change)
  int heartbeat_every = protocol::kHeartbeatEveryCycles;               // cycles between heartbeats
  int nmt_start_every = protocol::kNmtStartEveryCycles;                // while waiting for drives: cycles between NMT "start all nodes"
  int max_missed_cycles = 1;  // a joint's newest sample may be this many cycles old (bridged by prediction);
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

inline constexpr std::array<const char*, 5> kLoopStateNames{{"init", "waiting_for_drives", "operational", "safe_stop", "fault"}};
constexpr const char* to_string(LoopState s) { return enum_name(s, kLoopStateNames); }

inline constexpr std::array<const char*, 8> kFaultReasonNames{
    {"none", "joint_stale", "scheme_invalid", "overrun", "bus_off", "step_unsafe", "setpoint_stale", "obstacle_stale"}};
constexpr const char* to_string(FaultReason r) { return enum_name(r, kFaultReasonNames); }

inline constexpr std::array<const char*, 7> kRejectNames{{"wrong_crc", "repeated", "wrong_sequence", "wrong_length", "out_of_range", "unknown_id", "late"}};
constexpr const char* to_string(Reject r) { return enum_name(r, kRejectNames); }

// For a robot model type of J joints (Model fixes the scalar and the links): the J-joint message table
// (protocol/messages.hpp), at a period no shorter than that table's bus load allows. TaskDim and
// ControllerFeatures are the NtoaController's (the position or the pose task; the compiled-in terms).
template <typename Model, int MaxObstacles, int TaskDim = kPositionTask, unsigned ControllerFeatures = controller_feature::kDefault>
class ControlLoop {
  static constexpr int J = Model::kJoints;
  static_assert(J >= 1 && J <= protocol::kMaxBusJoints, "the drives are CAN nodes 1 .. 9");

 public:
  // The shortest period (whole microseconds) at which the arm's message table stays within 60 % of the bus
  // (protocol::kMaxBusLoad, worst case, CAN FD 1/5 Mbit/s): configure() refuses a shorter one.
  static constexpr std::uint32_t kMinPeriodUs = protocol::min_period_us<J>(protocol::BusTiming{});
  using Scalar = typename Model::scalar_type;
  using Controller = NtoaController<Model, MaxObstacles, TaskDim, ControllerFeatures>;
  using Reference = TaskReference<Scalar, TaskDim>;
  using Cell = CellInputs<Scalar, MaxObstacles, 4, TaskDim>;

  ControlLoop(hal::CanPort& port, hal::Clock& clock) : port_(port), clock_(clock) {}

  // Optional: a watchdog kicked at the end of every finish_cycle(), a sink for state-transition lines.
  void attach(hal::Watchdog& watchdog) { watchdog_ = &watchdog; }
  void attach(hal::LogSink& log) { log_ = &log; }

  // Validates everything before it changes anything: a refused configuration leaves the loop as it was.
  // invalid_loop_config names its field in refused_field().
  ConfigStatus configure(const typename Controller::Model& model, const SchemeParams<Scalar>& params,
                         const typename Controller::Obstacles& obstacles, const LoopConfig& config) {
    refused_field_ = config.first_invalid_field();
    if (refused_field_ == LoopConfigField::none && config.timing.period_us < kMinPeriodUs) {
      refused_field_ = LoopConfigField::period_us_bus_load;
    }
    if (refused_field_ == LoopConfigField::none && damper_overshoots(params, config.timing.period_us)) {
      refused_field_ = LoopConfigField::period_us_damper;
    }
    if (refused_field_ != LoopConfigField::none) return ConfigStatus::invalid_loop_config;
    const ConfigStatus s = controller_.configure(model, params, obstacles);
    if (s != ConfigStatus::ok) return s;
    config_ = config;
    // The publishing phases follow the cycle count, as cycles_ % every did.
    state_countdown_ = countdown_to_next(config.controller_state_every);
    heartbeat_countdown_ = countdown_to_next(config.heartbeat_every);
    timing_.configure(config.timing);
    checkers_ = make_checkers(config.max_missed_cycles);
    // The margin once in the controller's scalar (no double arithmetic per frame).
    position_margin_rad_ = lit<Scalar>(config.position_margin_rad);
    reset();
    return s;
  }

  // The explicit reset command: clears a latched fault and waits for every drive again.
  void reset() {
    state_ = controller_.configured() ? LoopState::waiting_for_drives : LoopState::init;
    fault_ = FaultReason::none;
    fault_joint_ = 0;
    timing_.restart();
    for (int j = 0; j < J; ++j) {
      checkers_[idx(j)].resync();
      sample_age_[idx(j)] = config_.max_missed_cycles + 1;  // nothing fresh yet
    }
    nmt_countdown_ = 0;
  }

  // Phase 1, at the cycle's due time: SYNC.
  void begin_cycle() {
    timing_.cycle_started(clock_.now_us());
    std::uint8_t payload[protocol::kSyncBytes];
    protocol::encode_sync(static_cast<std::uint8_t>(cycles_ & 0xFFu), payload);
    sync_protector_.protect(payload, sizeof payload);
    send(protocol::kSyncId, payload, sizeof payload, true);
  }

  // Phase 2, once the drives have answered: validate, compute, command, publish, tracking `reference`.
  void finish_cycle(const Reference& reference, Scalar dt_s) {
    set_reference(input_, reference);
    run_cycle(dt_s, kNoCell);
  }
  // The cycle with the reference and the obstacles from the bus: TASK_SETPOINT and OBSTACLE_UPDATE frames
  // go to `cell`, which gives r_d, r_d_dot and the tracked obstacles and judges the inputs' age (the
  // staleness policy: cell_inputs.hpp); a pose task's q_d and omega_d too.
  void finish_cycle(Cell& cell, Scalar dt_s) { run_cycle(dt_s, &cell); }
  // The position task's cycle, given r_d and r_d_dot (no TaskReference built and copied on the way).
  template <int D = TaskDim>
  void finish_cycle(const Vector3<Scalar>& desired_position_m, const Vector3<Scalar>& desired_velocity_mps, Scalar dt_s) {
    static_assert(D == kPositionTask, "a pose task's cycle takes a TaskReference, which carries the orientation");
    input_.desired_position_m = desired_position_m;
    input_.desired_velocity_mps = desired_velocity_mps;
    run_cycle(dt_s, kNoCell);
  }

  // Replaces the obstacles between cycles (the controller's set_obstacles/set_obstacle: the scheme's state
  // is kept, an invalid obstacle is refused and the previous one stays).
  ConfigStatus set_obstacles(const typename Controller::Obstacles& obstacles) { return controller_.set_obstacles(obstacles); }
  ConfigStatus set_obstacle(int index, const Obstacle<Scalar>& obstacle) { return controller_.set_obstacle(index, obstacle); }
  const Controller& controller() const { return controller_; }

  LoopState state() const { return state_; }
  CellVerdict cell_verdict() const { return cell_verdict_; }  // this cycle's, in cycles with the bus's inputs
  FaultReason fault() const { return fault_; }
  LoopConfigField refused_field() const { return refused_field_; }  // after configure() returned invalid_loop_config
  std::uint32_t rejected(Reject r) const { return rejected_[static_cast<std::size_t>(r)]; }
  std::uint32_t rejected_total() const {
    std::uint32_t n = 0;
    for (std::uint32_t r : rejected_) n += r;
    return n;
  }
  std::uint32_t stale_joint_cycles() const { return stale_joint_cycles_; }  // joint-cycles bridged or stale
  // Cycles since joint j's (0-based) newest accepted sample was taken: 0 = a sample of this cycle's SYNC.
  int sample_age(int joint) const { return sample_age_[idx(joint)]; }
  std::uint32_t send_failures() const { return send_failures_; }
  std::uint32_t overruns() const { return timing_.overruns(); }
  std::uint32_t worst_compute_us() const { return timing_.compute().worst_us(); }
  const CycleTiming& timing() const { return timing_; }
  std::uint64_t cycles() const { return cycles_; }
  const typename Controller::Result& last_result() const { return last_result_; }
  const Vector<Scalar, J>& last_command() const { return last_command_; }

 private:
  static constexpr std::size_t idx(int j) { return static_cast<std::size_t>(j); }

  // The cycle of phase 2 with the reference in input_, or from the bus's inputs (`cell` not kNoCell).
  // (Out of line, as one copy per kind of input: the stack budget is measured from it, tests/target/budget.py.)
  static constexpr std::nullptr_t kNoCell = nullptr;
  template <typename CellPointer>
  NTOA_NOINLINE void run_cycle(Scalar dt_s, CellPointer cell) {
    constexpr bool kFromBus = !std::is_same_v<CellPointer, std::nullptr_t>;
    const std::uint64_t start = clock_.now_us();
    const LoopState before = state_;
    receive_frames(cell);
    update_state_machine();
    if (state_ == LoopState::operational) predict_joints(dt_s);
    if constexpr (kFromBus) {
      if (state_ == LoopState::operational) apply_cell_inputs(*cell, before != LoopState::operational);
    }
    Vector<Scalar, J> command = Vector<Scalar, J>::Zero();
    if (state_ == LoopState::operational) {
      controller_.step(input_, dt_s, last_result_);
      if (last_result_.status == StepStatus::invalid_input) latch(LoopState::fault, FaultReason::scheme_invalid);
      else if (last_result_.status == StepStatus::unsafe) latch(LoopState::safe_stop, FaultReason::step_unsafe);
      else command = last_result_.qd_radps;
    }
    if constexpr (kFromBus) {
      if (cell_verdict_ == CellVerdict::reduced_speed) {
        saturate_uniformly(command, Vector<Scalar, J>(cell->reduced_speed_fraction() * controller_.model().joint_velocity_max_radps));
      }
    }
    if (state_ != LoopState::operational) command.setZero();
    send_command(command);
    publish(before);
    if (timing_.compute_finished(clock_.now_us() - start) && state_ == LoopState::operational) {
      latch(LoopState::safe_stop, FaultReason::overrun);  // this cycle's command is out; the next is zero
    }
    if (state_ != before) log_transition(before);
    ++cycles_;
    if (watchdog_ != nullptr) watchdog_->kick();
  }

  // The bus's inputs this cycle: on entering OPERATIONAL the reference starts at rest where the tool is;
  // then r_d, r_d_dot from the setpoints, each tracked obstacle where its track predicts it, the verdict.
  void apply_cell_inputs(Cell& cell, bool entered) {
    if (!cell.is_valid()) return latch(LoopState::fault, FaultReason::scheme_invalid);  // a policy that cannot judge
    const std::uint64_t now_us = cycles_ * config_.timing.period_us;
    if (entered) {
      ChainPose<Scalar, J, Model::kFeatures> pose;
      forward_kinematics(controller_.model(), input_.theta_rad, pose);
      if constexpr (TaskDim == kPoseTask) cell.start(pose.end_effector_m(), quaternion_of(pose.end_effector_rotation()), now_us);
      else cell.start(pose.end_effector_m(), now_us);
    }
    const TaskPoint<Scalar> r = cell.reference(now_us);
    input_.desired_position_m = r.position_m;
    input_.desired_velocity_mps = r.velocity_mps;
    if constexpr (TaskDim == kPoseTask) {
      const OrientationPoint<Scalar> o = cell.orientation(now_us);
      input_.orientation.desired = o.q;
      input_.orientation.desired_angular_velocity_radps = o.angular_velocity_radps;
    }
    for (int k = 0; k < controller_.obstacles().size(); ++k) {
      if (cell.tracked(k)) controller_.set_obstacle(k, cell.obstacle(k, now_us));
    }
    cell_verdict_ = cell.verdict(now_us);
    if (cell_verdict_ == CellVerdict::setpoint_stale) latch(LoopState::safe_stop, FaultReason::setpoint_stale);
    if (cell_verdict_ == CellVerdict::obstacle_stale) latch(LoopState::safe_stop, FaultReason::obstacle_stale);
  }

  NTOA_NOINLINE void latch(LoopState s, FaultReason reason, int joint = 0) {
    state_ = s;
    if (fault_ != FaultReason::none) return;
    fault_ = reason;
    fault_joint_ = static_cast<std::uint8_t>(joint);
    send_emergency();
  }

  // "ntoa: operational -> safe_stop (joint_stale, joint 4)", built without printf (small on targets).
  NTOA_NOINLINE void log_transition(LoopState before) {
    if (log_ == nullptr) return;
    char line[96];
    std::size_t n = 0;
    const auto put = [&](const char* text) {
      while (*text != '\0' && n + 1 < sizeof line) line[n++] = *text++;
    };
    put("ntoa: ");
    put(to_string(before));
    put(" -> ");
    put(to_string(state_));
    if (fault_ != FaultReason::none) {
      put(" (");
      put(to_string(fault_));
      if (fault_joint_ > 0) {
        const char joint[] = {',', ' ', 'j', 'o', 'i', 'n', 't', ' ', static_cast<char>('0' + fault_joint_), '\0'};
        put(joint);
      }
      put(")");
    }
    line[n] = '\0';
    log_->write_line(line);
  }

  // Each drive's E2E counter is the low nibble of the SYNC cycle it answered, so every sample has an age
  // in cycles: 0 = taken at this cycle's SYNC. Held samples grow one cycle older per cycle.
  template <typename CellPointer>
  NTOA_NOINLINE void receive_frames(CellPointer cell) {
    for (int j = 0; j < J; ++j) {
      if (sample_age_[idx(j)] < kAgeCap) ++sample_age_[idx(j)];
    }
    hal::CanFrame f;
    // Bounded: at most this many frames per cycle; a babbling node cannot hold the loop.
    for (int n = 0; n < kMaxFramesPerCycle && port_.receive(f) == hal::CanStatus::ok; ++n) {
      if constexpr (!std::is_same_v<CellPointer, std::nullptr_t>) {
        if (Cell::owns(f.id)) {
          cell->take(f, cycles_, config_.timing.period_us, controller_.obstacles().size());
          continue;
        }
      }
      accept(f);
    }
    for (int j = 0; j < J; ++j) {
      if (state_ == LoopState::operational && sample_age_[idx(j)] > 0 && stale_joint_cycles_ < UINT32_MAX) ++stale_joint_cycles_;
    }
  }

  // Ids of the message table other than joint states (drives' heartbeats and EMCYs; SYNC, commands or
  // NMT from another master would be a wiring fault, but not an unknown frame). Not used, not counted.
  static bool is_other_known_id(std::uint32_t id) {
    const bool heartbeat = id > protocol::kHeartbeatBase && id <= protocol::kHeartbeatBase + protocol::kControllerNode;
    const bool emergency = id > protocol::kEmergencyBase && id <= protocol::kEmergencyBase + protocol::kControllerNode;
    return heartbeat || emergency || id == protocol::kSyncId || id == protocol::kNmtId || id == protocol::kJointCommandId ||
           id == protocol::kControllerStateId || Cell::owns(id);
  }

  void accept(const hal::CanFrame& f) {
    const int j = static_cast<int>(f.id) - protocol::kJointStateBase - 1;
    if (j < 0 || j >= J) {
      if (!is_other_known_id(f.id)) count(Reject::unknown_id);
      return;
    }
    if (f.length != protocol::kJointStateBytes) return count(Reject::wrong_length);
    switch (checkers_[idx(j)].check(f.data, f.length)) {
      case protocol::E2eStatus::ok:
      case protocol::E2eStatus::ok_some_lost: break;
      case protocol::E2eStatus::wrong_crc: return count(Reject::wrong_crc);
      case protocol::E2eStatus::repeated: return count(Reject::repeated);
      case protocol::E2eStatus::wrong_sequence:
        // After a gap the counter has jumped: resynchronise so the drive can come back; freshness
        // counting, not the E2E counter, decides whether the gap was too long.
        checkers_[idx(j)].resync();
        return count(Reject::wrong_sequence);
      case protocol::E2eStatus::too_short: return count(Reject::wrong_length);
    }
    std::uint8_t payload[protocol::kJointStateBytes];
    for (std::size_t i = 0; i < protocol::kJointStateBytes; ++i) payload[i] = f.data[i];
    const protocol::JointStateWire w = protocol::decode_joint_state(payload);
    const Scalar position = ScalarTraits<Scalar>::from_binary_fraction(w.position_q32, protocol::kPositionFractionBits);
    const auto& model = controller_.model();
    if (position < model.joint_min_rad(j) - position_margin_rad_ || position > model.joint_max_rad(j) + position_margin_rad_) {
      return count(Reject::out_of_range);
    }
    const int age = (static_cast<int>(cycles_ & 0x0Fu) - static_cast<int>(f.data[1] & 0x0Fu)) & 0x0F;
    if (age > config_.max_missed_cycles) return count(Reject::late);  // a sample too old to use (or a replay)
    if (age > sample_age_[idx(j)]) return;  // older than the one held
    sample_position_(j) = position;
    sample_age_[idx(j)] = age;
  }

  // The joint positions the step uses: a sample taken at this cycle's SYNC as it is; an older one (within
  // the tolerance) advanced by the velocity commanded since (what an ideal velocity-controlled drive did
  // meanwhile), not held, which would feed the sample's age as delay into the loop.
  void predict_joints(Scalar dt_s) {
    for (int j = 0; j < J; ++j) {
      input_.theta_rad(j) = sample_position_(j);
      for (int k = 0; k < sample_age_[idx(j)] && k < config_.max_missed_cycles; ++k) input_.theta_rad(j) += dt_s * last_command_(j);
    }
  }

  void count(Reject r) {
    auto& n = rejected_[static_cast<std::size_t>(r)];
    if (n < UINT32_MAX) ++n;
  }

  void update_state_machine() {
    if (port_.bus_state() == hal::BusState::bus_off && (state_ == LoopState::operational || state_ == LoopState::waiting_for_drives)) {
      return latch(LoopState::fault, FaultReason::bus_off);
    }
    bool all_fresh = true;
    int stale_joint = 0;
    for (int j = 0; j < J; ++j) {
      all_fresh = all_fresh && sample_age_[idx(j)] == 0;
      if (stale_joint == 0 && sample_age_[idx(j)] > config_.max_missed_cycles) stale_joint = j + 1;
    }
    if (state_ == LoopState::waiting_for_drives && all_fresh) {
      controller_.reset();
      state_ = LoopState::operational;
    } else if (state_ == LoopState::operational && stale_joint != 0) {
      latch(LoopState::safe_stop, FaultReason::joint_stale, stale_joint);
    }
  }

  NTOA_NOINLINE void send_command(const Vector<Scalar, J>& qd) {
    protocol::JointCommandWireOf<J> w{};
    for (int j = 0; j < J; ++j) {
      w.velocity_q28[j] = static_cast<std::int32_t>(ScalarTraits<Scalar>::to_binary_fraction(qd(j), protocol::kCommandFractionBits));
    }
    w.controller_state = static_cast<std::uint8_t>(state_);
    std::uint8_t payload[protocol::joint_command_bytes(J)];
    protocol::encode_joint_command(w, payload);
    // The alive counter is the low byte of this cycle's SYNC (one command per cycle, so it still advances
    // by one): a drive can tell a command that answers its latest SYNC from a late one (docs/protocol.md).
    command_protector_.protect(payload, sizeof payload, static_cast<std::uint8_t>(cycles_ & 0xFFu));
    send(protocol::kJointCommandId, payload, sizeof payload, true);
    last_command_ = qd;
  }

  // Controller state (periodic and on change), heartbeat, and NMT start while waiting for drives.
  NTOA_NOINLINE void publish(LoopState before) {
    if (state_ != before) nmt_countdown_ = 0;
    if (due(state_countdown_, config_.controller_state_every) || state_ != before) send_controller_state();
    if (due(heartbeat_countdown_, config_.heartbeat_every)) {
      const auto nmt = state_ == LoopState::init || state_ == LoopState::waiting_for_drives ? protocol::NmtState::pre_operational
                                                                                             : protocol::NmtState::operational;
      const std::uint8_t payload[protocol::kHeartbeatBytes] = {static_cast<std::uint8_t>(nmt)};
      send(static_cast<std::uint16_t>(protocol::kHeartbeatBase + protocol::kControllerNode), payload, sizeof payload, false);
    }
    if (state_ == LoopState::waiting_for_drives && due(nmt_countdown_, config_.nmt_start_every)) {
      const std::uint8_t payload[protocol::kNmtBytes] = {static_cast<std::uint8_t>(protocol::NmtCommand::start), 0};
      send(protocol::kNmtId, payload, sizeof payload, false);
    }
  }

  // Publishing periods as countdowns: a 64-bit cycles_ % every per cycle is a libgcc division on a 32-bit
  // core (a few hundred instructions on the M3's critical path). True when due, and restarts the countdown.
  static bool due(std::uint32_t& countdown, int every) {
    if (countdown != 0) {
      --countdown;
      return false;
    }
    countdown = static_cast<std::uint32_t>(every - 1);
    return true;
  }
  std::uint32_t countdown_to_next(int every) const {
    const auto n = static_cast<std::uint64_t>(every);
    return static_cast<std::uint32_t>((n - cycles_ % n) % n);
  }

  void send_controller_state() {
    protocol::ControllerStateWire w{};
    w.state = static_cast<std::uint8_t>(state_);
    w.fault = static_cast<std::uint8_t>(fault_);
    w.step_status = static_cast<std::uint8_t>(last_result_.status);
    const std::uint32_t rejects = rejected_total();
    w.rejected_frames = static_cast<std::uint16_t>(rejects > 0xFFFFu ? 0xFFFFu : rejects);
    w.overruns = static_cast<std::uint16_t>(timing_.overruns() > 0xFFFFu ? 0xFFFFu : timing_.overruns());
    std::uint8_t payload[protocol::kControllerStateBytes];
    protocol::encode_controller_state(w, payload);
    state_protector_.protect(payload, sizeof payload);
    send(protocol::kControllerStateId, payload, sizeof payload, true);
  }

  void send_emergency() {
    std::uint16_t code = protocol::kEmcySoftware;
    if (fault_ == FaultReason::joint_stale) code = protocol::kEmcyHeartbeat;
    if (fault_ == FaultReason::bus_off) code = protocol::kEmcyCommunication;
    std::uint8_t payload[protocol::kEmergencyBytes];
    protocol::encode_emergency(code, static_cast<std::uint8_t>(fault_), static_cast<std::uint8_t>(fault_joint_), payload);
    send(static_cast<std::uint16_t>(protocol::kEmergencyBase + protocol::kControllerNode), payload, sizeof payload, true);
  }

  void send(std::uint16_t id, const std::uint8_t* payload, std::size_t length, bool fd) {
    if (port_.send(hal::make_frame(id, payload, length, fd)) != hal::CanStatus::ok && send_failures_ < UINT32_MAX) ++send_failures_;
  }

  static constexpr int kMaxFramesPerCycle = 64;
  static constexpr int kAgeCap = 1000;

  hal::CanPort& port_;
  hal::Clock& clock_;
  hal::Watchdog* watchdog_ = nullptr;
  hal::LogSink* log_ = nullptr;
  Controller controller_{};
  LoopConfig config_{};
  CycleTiming timing_{};
  LoopState state_ = LoopState::init;
  FaultReason fault_ = FaultReason::none;
  LoopConfigField refused_field_ = LoopConfigField::none;
  CellVerdict cell_verdict_ = CellVerdict::go;
  std::uint8_t fault_joint_ = 0;  // 1 .. J, 0 none (beside the other bytes: in their padding)

  // The damper mode's h k above 1 at the configured period (clearance_margin.hpp's premise).
  static bool damper_overshoots(const SchemeParams<Scalar>& params, std::uint32_t period_us) {
    if (!Controller::kHasClearanceConstraint || !params.uses_damper() || !params.damper.is_valid()) return false;
    return damper_gain_per_period(params.damper, seconds_of_us<Scalar>(period_us)) > Scalar(1);
  }
  std::array<protocol::E2eChecker, J> checkers_ = make_checkers(LoopConfig{}.max_missed_cycles);
  protocol::E2eLongProtector command_protector_{protocol::kJointCommandId};
  protocol::E2eProtector sync_protector_{protocol::kSyncId};
  protocol::E2eProtector state_protector_{protocol::kControllerStateId};
  std::array<int, J> sample_age_{};                              // cycles since each joint's newest sample
  Vector<Scalar, J> sample_position_ = Vector<Scalar, J>::Zero();  // that sample
  // The step's input (joint positions from predict_joints), a member so that it is not a temporary on the
  // stack underneath the step.
  typename Controller::Input input_{Vector<Scalar, J>::Zero(), Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero()};
  Scalar position_margin_rad_{};  // positions accepted within [min - margin, max + margin]
  Vector<Scalar, J> last_command_ = Vector<Scalar, J>::Zero();
  typename Controller::Result last_result_{};
  std::array<std::uint32_t, static_cast<std::size_t>(Reject::count)> rejected_{};
  std::uint32_t send_failures_ = 0, stale_joint_cycles_ = 0;
  std::uint32_t state_countdown_ = 0, heartbeat_countdown_ = 0, nmt_countdown_ = 0;  // cycles to the next (publish)
  std::uint64_t cycles_ = 0;

  // E2E tolerates as many lost frames in a row as a sample may be old (counter delta max_missed + 1); the
  // freshness count decides the rest.
  static std::array<protocol::E2eChecker, J> make_checkers(int max_missed_cycles) {
    return make_checkers(static_cast<std::uint8_t>(max_missed_cycles + 1), std::make_index_sequence<J>{});
  }
  // The data ids' CRC registers are constant expressions: no CRC is run to build the checkers (each would be
  // a call in flash).
  template <std::size_t... Joint>
  static std::array<protocol::E2eChecker, J> make_checkers(std::uint8_t max_delta, std::index_sequence<Joint...>) {
    constexpr std::uint8_t kRegisters[] = {protocol::e2e_id_register(static_cast<std::uint16_t>(protocol::kJointStateBase + 1 + Joint))...};
    return {{protocol::E2eChecker::from_id_register(kRegisters[Joint], max_delta)...}};
  }
};

}  // namespace ntoa::app
