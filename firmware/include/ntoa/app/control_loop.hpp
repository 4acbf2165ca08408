// SPDX-License-Identifier: Apache-2.0
// ntoa/app/control_loop.hpp - the firmware's control-loop application: the state machine that orchestrates a
// cycle in two phases, as on a CANopen SYNC-driven bus:
//   begin_cycle():  the drive link starts the cycle (ntoa-fd: SYNC); every drive samples and answers;
//   finish_cycle(): the received frames go to the cell (setpoints, obstacles) or the drive link (joint states,
//                   validated and aged), the scheme of eq. (6) runs on validated joint positions only, the
//                   command is saturated and sent, and the loop publishes its state (loop_publisher.hpp).
// The task is the tool's position (m = 3, the paper's) or its full pose (m = 6): the cycle's TaskReference
// (task_reference.hpp) carries r_d, r_d_dot and, for the pose task, q_d and omega_d. States, faults and
// refusals: loop_state.hpp; configuration: loop_config.hpp; the drive side: drive_link.hpp. Outside
// OPERATIONAL every command is exactly zero. Faults latch with a reason (sent once as EMCY, then in every
// CONTROLLER_STATE); compute time and lateness are measured through the HAL clock (cycle_timing.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "ntoa/app/cell_inputs.hpp"
#include "ntoa/app/cycle_timing.hpp"
#include "ntoa/app/drive_link.hpp"
#include "ntoa/app/frame_sender.hpp"
#include "ntoa/app/loop_config.hpp"
#include "ntoa/app/loop_publisher.hpp"
#include "ntoa/app/loop_state.hpp"
#include "ntoa/app/ntoa_fd_link.hpp"
#include "ntoa/app/task_reference.hpp"
#include "ntoa/compiler.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/control/saturation.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/hal/log_sink.hpp"
#include "ntoa/hal/watchdog.hpp"
#include "ntoa/protocol/bus_load.hpp"

namespace ntoa::app {

// For a robot model type of J joints (Model fixes the scalar and the links): the J-joint message table
// (protocol/messages.hpp), at a period no shorter than that table's bus load allows. TaskDim and
// ControllerFeatures are the NtoaController's (the position or the pose task; the compiled-in terms); Link is
// the drive-link profile (drive_link.hpp).
template <typename Model, int MaxObstacles, int TaskDim = kPositionTask,
          unsigned ControllerFeatures = controller_feature::kDefault,
          typename Link = NtoaFdLink<typename Model::scalar_type, Model::kJoints>>
class ControlLoop {
  static constexpr int J = Model::kJoints;
  static_assert(is_drive_link_v<Link, typename Model::scalar_type>,
                "Link must be a drive-link profile (drive_link.hpp)");

 public:
  // The shortest period (whole microseconds) at which the arm's message table stays within 60 % of the bus
  // (protocol::kMaxBusLoad, worst case, CAN FD 1/5 Mbit/s): configure() refuses a shorter one.
  static constexpr std::uint32_t kMinPeriodUs = protocol::min_period_us<J>(protocol::BusTiming{});
  using Scalar = typename Model::scalar_type;
  using Controller = NtoaController<Model, MaxObstacles, TaskDim, ControllerFeatures>;
  using Reference = TaskReference<Scalar, TaskDim>;
  using Cell = CellInputs<Scalar, MaxObstacles, 4, TaskDim>;

  ControlLoop(hal::CanPort& port, hal::Clock& clock) : sender_(port), clock_(clock) {}

  // Optional: a watchdog kicked at the end of every finish_cycle(), a sink for state-transition lines.
  void attach(hal::Watchdog& watchdog) { watchdog_ = &watchdog; }
  void attach(hal::LogSink& log) { log_ = &log; }

  // Validates everything before it changes anything: a refused configuration leaves the loop as it was.
  // invalid_loop_config names its field in refused_field().
  ConfigStatus configure(const typename Controller::Model& model, const SchemeParams<Scalar>& params,
                         const typename Controller::Obstacles& obstacles, const LoopConfig& config) {
    refused_field_ = loop_refusal<Controller::kHasClearanceConstraint>(params, config, kMinPeriodUs);
    if (refused_field_ != LoopConfigField::none) return ConfigStatus::invalid_loop_config;
    const ConfigStatus s = controller_.configure(model, params, obstacles);
    if (s != ConfigStatus::ok) return s;
    config_ = config;
    publisher_.configure(config, cycles_);
    timing_.configure(config.timing);
    link_.configure(config, lit<Scalar>(config.position_margin_rad));
    reset();
    return s;
  }

  // The explicit reset command: clears a latched fault and waits for every drive again.
  void reset() {
    status_ = {controller_.configured() ? LoopState::waiting_for_drives : LoopState::init, FaultReason::none, 0};
    timing_.restart();
    link_.reset(config_);
  }

  // Phase 1, at the cycle's due time.
  void begin_cycle() {
    timing_.cycle_started(clock_.now_us());
    link_.begin_cycle(sender_, cycles_);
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
  void finish_cycle(const Vector3<Scalar>& desired_position_m, const Vector3<Scalar>& desired_velocity_mps,
                    Scalar dt_s) {
    static_assert(D == kPositionTask, "a pose task's cycle takes a TaskReference, which carries the orientation");
    input_.desired_position_m = desired_position_m;
    input_.desired_velocity_mps = desired_velocity_mps;
    run_cycle(dt_s, kNoCell);
  }

  // Replaces the obstacles between cycles (the controller's set_obstacles/set_obstacle: the scheme's state
  // is kept, an invalid obstacle is refused and the previous one stays).
  ConfigStatus set_obstacles(const typename Controller::Obstacles& obstacles) {
    return controller_.set_obstacles(obstacles);
  }
  ConfigStatus set_obstacle(int index, const Obstacle<Scalar>& obstacle) {
    return controller_.set_obstacle(index, obstacle);
  }
  const Controller& controller() const { return controller_; }
  const Link& link() const { return link_; }

  LoopState state() const { return status_.state; }
  CellVerdict cell_verdict() const { return cell_verdict_; }  // this cycle's, in cycles with the bus's inputs
  FaultReason fault() const { return status_.fault; }
  LoopConfigField refused_field() const { return refused_field_; }  // after configure() returned invalid_loop_config
  std::uint32_t rejected(Reject r) const { return rejects_.of(r); }
  std::uint32_t rejected_total() const { return rejects_.total(); }
  std::uint32_t stale_joint_cycles() const {
    return link_.receiver().stale_joint_cycles();
  }  // joint-cycles bridged or stale
  // Cycles since joint j's (0-based) newest accepted sample was taken: 0 = a sample of this cycle's SYNC.
  int sample_age(int joint) const { return link_.receiver().sample_age(joint); }
  std::uint32_t send_failures() const { return sender_.failures(); }
  std::uint32_t overruns() const { return timing_.overruns(); }
  std::uint32_t worst_compute_us() const { return timing_.compute().worst_us(); }
  const CycleTiming& timing() const { return timing_; }
  std::uint64_t cycles() const { return cycles_; }
  const typename Controller::Result& last_result() const { return last_result_; }
  const Vector<Scalar, J>& last_command() const { return last_command_; }

 private:
  // The cycle of phase 2 with the reference in input_, or from the bus's inputs (`cell` not kNoCell).
  // (Out of line, as one copy per kind of input: the stack budget is measured from it, tests/target/budget.py.)
  static constexpr std::nullptr_t kNoCell = nullptr;
  template <typename CellPointer>
  NTOA_NOINLINE void run_cycle(Scalar dt_s, CellPointer cell) {
    constexpr bool kFromBus = !std::is_same_v<CellPointer, std::nullptr_t>;
    const std::uint64_t start = clock_.now_us();
    const LoopState before = status_.state;
    receive_frames(cell);
    update_state_machine();
    if (operational()) link_.receiver().predict(input_.theta_rad, last_command_, dt_s, config_.max_missed_cycles);
    if constexpr (kFromBus) {
      if (operational()) apply_cell_inputs(*cell, before != LoopState::operational);
    }
    Vector<Scalar, J> command = Vector<Scalar, J>::Zero();
    if (operational()) {
      controller_.step(input_, dt_s, last_result_);
      if (last_result_.status == StepStatus::invalid_input) {
        latch(LoopState::fault, FaultReason::scheme_invalid);
      } else if (last_result_.status == StepStatus::unsafe) {
        latch(LoopState::safe_stop, FaultReason::step_unsafe);
      } else {
        command = last_result_.qd_radps;
      }
    }
    if constexpr (kFromBus) {
      if (cell_verdict_ == CellVerdict::reduced_speed) {
        saturate_uniformly(
            command, Vector<Scalar, J>(cell->reduced_speed_fraction() * controller_.model().joint_velocity_max_radps));
      }
    }
    if (!operational()) command.setZero();
    link_.send_command(sender_, command, status_.state, cycles_);
    last_command_ = command;
    publish(before);
    if (timing_.compute_finished(clock_.now_us() - start) && operational()) {
      latch(LoopState::safe_stop, FaultReason::overrun);  // this cycle's command is out; the next is zero
    }
    if (status_.state != before) LoopPublisher::log_transition(log_, before, status_);
    ++cycles_;
    if (watchdog_ != nullptr) watchdog_->kick();
  }

  bool operational() const { return status_.state == LoopState::operational; }

  // The bus's inputs this cycle: on entering OPERATIONAL the reference starts at rest where the tool is;
  // then r_d, r_d_dot from the setpoints, each tracked obstacle where its track predicts it, the verdict.
  void apply_cell_inputs(Cell& cell, bool entered) {
    if (!cell.is_valid()) return latch(LoopState::fault, FaultReason::scheme_invalid);  // a policy that cannot judge
    const std::uint64_t now_us = cycles_ * config_.timing.period_us;
    if (entered) {
      ChainPose<Scalar, J, Model::kFeatures> pose;
      forward_kinematics(controller_.model(), input_.theta_rad, pose);
      if constexpr (TaskDim == kPoseTask)
        cell.start(pose.end_effector_m(), quaternion_of(pose.end_effector_rotation()), now_us);
      else
        cell.start(pose.end_effector_m(), now_us);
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

  // After the command: the loop's own frames, then the drive link's (out of line: its arguments are not on the
  // cycle's stack underneath the step).
  NTOA_NOINLINE void publish(LoopState before) {
    publisher_.publish(sender_, status_, before,
                       {static_cast<std::uint8_t>(last_result_.status), rejects_, timing_.overruns()}, config_);
    link_.publish(sender_, status_.state == LoopState::waiting_for_drives, status_.state != before, config_);
  }

  NTOA_NOINLINE void latch(LoopState s, FaultReason reason, int joint = 0) {
    status_.state = s;
    if (status_.fault != FaultReason::none) return;
    status_.fault = reason;
    status_.fault_joint = static_cast<std::uint8_t>(joint);
    LoopPublisher::send_emergency(sender_, status_);
  }

  // Every frame received this cycle, bounded: at most kMaxFramesPerCycle, so a babbling node cannot hold the loop.
  template <typename CellPointer>
  NTOA_NOINLINE void receive_frames(CellPointer cell) {
    link_.receiver().age();
    hal::CanFrame f;
    for (int n = 0; n < kMaxFramesPerCycle && sender_.port().receive(f) == hal::CanStatus::ok; ++n) {
      if constexpr (!std::is_same_v<CellPointer, std::nullptr_t>) {
        if (Cell::owns(f.id)) {
          cell->take(f, cycles_, config_.timing.period_us, controller_.obstacles().size());
          continue;
        }
      }
      if (link_.take(f, cycles_, controller_.model(), config_, rejects_)) continue;
      if (!LoopPublisher::is_own_id(f.id) && !Cell::owns(f.id)) rejects_.count(Reject::unknown_id);
    }
    if (operational()) link_.receiver().count_stale();
  }

  void update_state_machine() {
    const bool running = status_.state == LoopState::operational || status_.state == LoopState::waiting_for_drives;
    if (sender_.port().bus_state() == hal::BusState::bus_off && running)
      return latch(LoopState::fault, FaultReason::bus_off);
    if (status_.state == LoopState::waiting_for_drives && link_.receiver().all_fresh()) {
      controller_.reset();
      status_.state = LoopState::operational;
    } else if (operational()) {
      if (const int stale = link_.receiver().first_stale_joint(config_.max_missed_cycles); stale != 0) {
        latch(LoopState::safe_stop, FaultReason::joint_stale, stale);
      }
    }
  }

  static constexpr int kMaxFramesPerCycle = 64;

  // (ordered so that the narrow members share their words: the loop's static RAM is a target budget)
  FrameSender sender_;  // the port, and the frames it refused
  hal::Clock& clock_;
  hal::Watchdog* watchdog_ = nullptr;
  hal::LogSink* log_ = nullptr;
  LoopPublisher publisher_{};
  Controller controller_{};
  LoopConfig config_{};
  CycleTiming timing_{};
  Link link_{};
  // The step's input (joint positions from the link's prediction), a member so that it is not a temporary on
  // the stack underneath the step.
  typename Controller::Input input_{Vector<Scalar, J>::Zero(), Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero()};
  Vector<Scalar, J> last_command_ = Vector<Scalar, J>::Zero();
  typename Controller::Result last_result_{};
  std::uint64_t cycles_ = 0;
  RejectCounts rejects_{};
  LoopStatus status_{};
  LoopConfigField refused_field_ = LoopConfigField::none;
  CellVerdict cell_verdict_ = CellVerdict::go;
};

}  // namespace ntoa::app
