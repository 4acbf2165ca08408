// SPDX-License-Identifier: Apache-2.0
// bus_run.cpp - the discrete run over the loopback bus (bus_run.hpp): the arm's drives, the cell's nodes and the
// firmware's ControlLoop behind the fault injector, judged at the drives' true joints, for 6 to 8 joints.
#include "bus/bus_run.hpp"

#include <memory>

#include "bus/cell_nodes.hpp"
#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/sim/cycle_rig.hpp"
#include "ntoa/sim/config_refusal.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

namespace ntoa::sim {

namespace {

constexpr long kStartupLimitCycles = 1000;  // the drives must be fresh within 1000 cycles of power-up (1 s at 1 kHz)

// The controller (tracking a task of TaskDim), the arm's drives and the cell's node (planner and
// perception: cell_nodes.hpp) on one bus.
template <typename Model, int TaskDim>
using LoopbackRig = CycleRig<Model, kMaxObstacles, 2 + Model::kJoints, 64, TaskDim>;

template <typename Model, int TaskDim>
struct Rig {
  using Scalar = typename Model::scalar_type;
  static constexpr int kTaskDim = TaskDim;
  // Every obstacle is perception's when the scenario has an obstacle rate.
  explicit Rig(const Scenario& sc) : cell(cell::bus_input_policy<Scalar>(sc, sc.obstacle_rate_hz > 0)) {}
  SettableClock clock;
  LoopbackRig<Model, TaskDim> cycle{clock};
  typename LoopbackRig<Model, TaskDim>::Loop::Cell cell;
};

// The controller's refusals of the cell's frames, by reason (none counted in a clean run).
template <typename Cell>
void fill_cell_report(BusReport& b, const Cell& cell, const FaultInjector& injector) {
  for (int c = 0; c < static_cast<int>(FaultClass::count); ++c) {
    const auto fault = static_cast<FaultClass>(c);
    if (fault != FaultClass::silence)
      b.injected[std::string("cell_") + to_string(fault)] = injector.injected_on_cell_streams(fault);
  }
  for (int k = 0; k < static_cast<int>(app::CellReject::count); ++k) {
    b.detected[std::string("controller_cell_") + app::to_string(static_cast<app::CellReject>(k))] =
        cell.rejected(static_cast<app::CellReject>(k));
  }
  for (int k = 0; k < static_cast<int>(SetpointReject::count); ++k) {
    b.detected[std::string("controller_setpoint_") + to_string(static_cast<SetpointReject>(k))] =
        cell.setpoint_rejected(static_cast<SetpointReject>(k));
  }
  b.setpoints_accepted = cell.setpoints_accepted();
  b.obstacle_updates_accepted = cell.obstacle_updates_accepted();
}

// One period of the loop: the reference from the planner's frames (cell inputs) or handed over directly,
// and the obstacles from the perception's frames or moved by the harness (exact perception).
template <typename Rig, typename Reference>
void compute_cycle(Rig& holder, const Scenario& sc, bool from_bus, const Reference& reference, double t,
                   typename Rig::Scalar h) {
  auto& rig = holder.cycle;
  using Scalar = typename Rig::Scalar;
  if (sc.obstacle_rate_hz <= 0) {
    for (std::size_t k = 0; k < sc.motions.size(); ++k) {
      if (sc.motions[k].moves())
        rig.loop().set_obstacle(static_cast<int>(k), sc.obstacle_at(k, t).template cast<Scalar>());
    }
  }
  if (from_bus) return rig.loop().finish_cycle(holder.cell, h);
  rig.compute(reference, h);
}

template <typename Rig>
DriveCounters drives_total(const Rig& rig) {
  DriveCounters sum;
  for (int j = 0; j < Rig::kDrives; ++j) sum += rig.drive(j).counters();
  return sum;
}

template <typename Loop>
void fill_controller_report(BusReport& b, const Loop& loop) {
  for (int k = 0; k < static_cast<int>(app::Reject::count); ++k) {
    b.detected[std::string("controller_") + app::to_string(static_cast<app::Reject>(k))] =
        loop.rejected(static_cast<app::Reject>(k));
  }
  b.detected["controller_stale_joint_cycles"] = loop.stale_joint_cycles();
  b.detected_total = 0;
  for (const auto& [key, n] : b.detected) b.detected_total += n;
  b.final_state = app::to_string(loop.state());
  b.fault_reason = app::to_string(loop.fault());
  b.overruns = loop.overruns();
  b.late_cycles = loop.timing().late_cycles();
  b.worst_compute_us = loop.worst_compute_us();
}

// The drives --silence names fall silent from their time on.
template <typename CycleRig>
void silence_drives(const FaultSpec& faults, double t, std::vector<bool>& silenced, CycleRig& rig,
                    FaultInjector& injector) {
  for (std::size_t i = 0; i < silenced.size(); ++i) {
    if (!silenced[i] && t >= faults.silences[i].second) {
      silenced[i] = true;
      rig.drive(faults.silences[i].first - 1).set_silent(true);
      injector.count_silence();
    }
  }
}

}  // namespace

void fill_drive_report(BusReport& b, const FaultInjector& inj, const DriveCounters& sum) {
  b.used = true;
  for (int c = 0; c < static_cast<int>(FaultClass::count); ++c) {
    b.injected[to_string(static_cast<FaultClass>(c))] = inj.injected(static_cast<FaultClass>(c));
  }
  b.injected_total = inj.injected_total();
  b.detected["drives_wrong_crc"] = sum.wrong_crc;
  b.detected["drives_repeated"] = sum.repeated;
  b.detected["drives_wrong_sequence"] = sum.wrong_sequence;
  b.detected["drives_lost_commands"] = sum.commands_lost;
  b.detected["drives_command_timeouts"] = sum.command_timeouts;
  b.unsafe_commands = inj.unsafe_commands();
  b.commands = inj.commands_seen();
}

// The loop configured for the scenario, or the run failed as refused input naming the field.
template <typename Loop, typename Model>
bool configure_loop(Loop& loop, const Scenario& sc, const Model& model, const SchemeParams<double>& params,
                    const app::LoopConfig& config, Monitor<Model>& m) {
  using Scalar = typename Loop::Scalar;
  ObstacleSet<Scalar, kMaxObstacles> obstacles;
  for (const auto& ob : sc.obstacles) obstacles.add(ob.template cast<Scalar>());
  const auto scalar_params = params.template cast<Scalar>();
  const ConfigStatus cs = loop.configure(model.template cast<Scalar>(), scalar_params, obstacles, config);
  const cell::MaybeRefusal refusal =
      config_refusal<typename Loop::Controller>(cs, scalar_params, app::to_string(loop.refused_field()));
  if (!refusal) return true;
  m.fail(0.0, refusal->message(), Outcome::input_rejected);
  return false;
}

template <typename Model, typename Scalar, int TaskDim>
void run_over_loopback(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise,
                       const SchemeParams<double>& params, const Model& model, Monitor<Model>& m, RunResult& r) {
  constexpr int J = Model::kJoints;
  using ControllerModel = RobotModel<Scalar, J, Model::kLinks, Model::kFeatures>;
  auto holder = std::make_unique<Rig<ControllerModel, TaskDim>>(sc);
  auto& rig = holder->cycle;
  constexpr int kControllerNode = std::decay_t<decltype(rig)>::kControllerNode;
  const double h = 1.0 / o.rate_hz;
  app::LoopConfig config;
  config.timing.period_us = cell::loop_period_us(o.rate_hz);
  if (!configure_loop(rig.loop(), sc, model, params, config, m)) return;
  FaultInjector injector(o.faults, kControllerNode, model.joint_velocity_max_radps, config.max_missed_cycles);
  rig.bus().set_fault_hook(&injector);
  injector.set_cell_node(1 + J);  // spare_port(0), the cell's node
  rig.boot_drives(Vector<double, J>(sc.theta0_rad), model.joint_velocity_max_radps, o.drive);
  const TruthObserver<Model, TaskDim> observer(sc, model, params);
  const cell::CellReference reference(sc);
  CellNodes cell_nodes(sc, o.faults, o.rate_hz, rig.spare_port(0));
  const bool from_bus = cell_nodes.planner() || cell_nodes.perception();

  std::vector<bool> silenced(o.faults.silences.size(), false);
  const long steps = std::lround(sc.path.duration_s * o.rate_hz);
  const Scalar h_scalar = ScalarTraits<Scalar>::from_double(h);
  long k_traj = -1;  // trajectory step; starts with the first OPERATIONAL cycle
  for (long cycle = 0; k_traj <= steps; ++cycle) {
    if (k_traj < 0 && cycle > kStartupLimitCycles) {
      m.fail(0.0, "the drives never all reported within the start-up limit");
      break;
    }
    const double t = static_cast<double>(k_traj < 0 ? 0 : k_traj) * h;
    silence_drives(o.faults, t, silenced, rig, injector);
    holder->clock.set_us(static_cast<std::uint64_t>(cycle) * config.timing.period_us);
    rig.start_cycle();
    cell_nodes.send(static_cast<long>(rig.loop().cycles()), t, k_traj >= 0);  // the SYNC just sent
    rig.drives_answer();
    compute_cycle(*holder, sc, from_bus, reference.at<Scalar, TaskDim>(t), t, h_scalar);
    rig.drives_read();
    if (k_traj < 0 && rig.loop().state() == app::LoopState::operational) k_traj = 0;

    const Vector<double, J> theta = rig.positions_rad();
    if (k_traj >= 0) {
      const bool stopped = rig.loop().state() != app::LoopState::operational;
      if (stopped && r.bus.safe_stop_at_s < 0) {
        r.bus.safe_stop_at_s = t;
        m.expect_tracking(false);
      }
      StepResult<double, J, TaskDim> s = to_double_result(rig.loop().last_result());
      const StepResult<double, J, TaskDim> truth = observer.at(t, theta);
      s.error_m = truth.error_m;
      if constexpr (TaskDim == kPoseTask) s.orientation_error_rad = truth.orientation_error_rad;
      s.min_distance_m = truth.min_distance_m;
      s.nearest_link = truth.nearest_link;
      r.arithmetic_saturated = r.arithmetic_saturated || s.has(StepCondition::arithmetic_saturated);
      if (!m.observe(t, s, theta)) break;
      r.steps = k_traj + 1;
    }
    const Vector<double, J> disturbance = joint_disturbance<TaskDim>(model, theta, noise.at(t));
    rig.advance(h, disturbance);
    if (k_traj >= 0) ++k_traj;
  }
  r.evaluations = r.steps;
  fill_drive_report(r.bus, injector, drives_total(rig));
  r.bus.kind = "loopback";
  if (from_bus) {
    fill_cell_report(r.bus, holder->cell, injector);
    r.bus.setpoints_sent = cell_nodes.setpoints_sent();
    r.bus.obstacle_updates_sent = cell_nodes.obstacle_updates_sent();
  }
  fill_controller_report(r.bus, rig.loop());
  r.bus.frames_sent = static_cast<long>(rig.bus().sent());
  r.bus.queue_overflows = static_cast<long>(rig.bus().overflows());
  if (r.bus.unsafe_commands > 0 && !r.failed)
    m.fail(r.final_time_s, std::to_string(r.bus.unsafe_commands) + " unsafe command(s) sent",
           Outcome::safety_violation);
}

#define NTOA_LOOPBACK_RUN(JOINTS, SCALAR, TASK)                                          \
  template void run_over_loopback<cell::ArmModel<JOINTS>, SCALAR, TASK>(                 \
      const Scenario&, const RunOptions&, const NoiseSpec&, const SchemeParams<double>&, \
      const cell::ArmModel<JOINTS>&, Monitor<cell::ArmModel<JOINTS>>&, RunResult&);
#define NTOA_LOOPBACK_RUNS_OF(JOINTS, TASK) \
  NTOA_LOOPBACK_RUN(JOINTS, double, TASK) NTOA_LOOPBACK_RUN(JOINTS, float, TASK) NTOA_LOOPBACK_RUN(JOINTS, Q32, TASK)
#define NTOA_LOOPBACK_RUNS(JOINTS) NTOA_LOOPBACK_RUNS_OF(JOINTS, kPositionTask) NTOA_LOOPBACK_RUNS_OF(JOINTS, kPoseTask)
NTOA_LOOPBACK_RUNS(6)
NTOA_LOOPBACK_RUNS(7)
NTOA_LOOPBACK_RUNS(8)
#undef NTOA_LOOPBACK_RUNS
#undef NTOA_LOOPBACK_RUNS_OF
#undef NTOA_LOOPBACK_RUN

}  // namespace ntoa::sim
