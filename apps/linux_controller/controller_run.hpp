// SPDX-License-Identifier: Apache-2.0
// ntoa-controller's cycles (controller.hpp): the schedule (wall clock or lock-step), the wait for the arm's
// drives, the firmware's ControlLoop for the cell's arm in the chosen scalar, and the JSON report.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "controller.hpp"
#include "ntoa/cell/arm_instances.hpp"
#include "ntoa/cell/cell_input_policy.hpp"
#include "ntoa/cell/cell_reference.hpp"
#include "ntoa/hal/posix_clock.hpp"
#include "ntoa/hal/socketcan_port.hpp"

namespace ntoa::controller {

// The loop's clock in lock-step: exactly one period per cycle and nothing in between, so the loop sees no
// lateness and no compute time, and neither can trip an overrun however busy the machine is.
// Final, never deleted through Clock (hal/README.md: the HAL has no virtual destructors).
class LockstepClock final : public hal::Clock {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
 public:
  std::uint64_t now_us() const override { return now_us_; }
  void set_us(std::uint64_t t_us) { now_us_ = t_us; }

 private:
  std::uint64_t now_us_ = 0;
};

// When cycle k starts, which clock the loop reads, and until when (wall clock) a cycle waits for the
// drives' states: on the wall clock, cycle k is due at t0 + k periods and waits up to the window; in
// lock-step it starts at once, its loop time is t0 + k periods, and it waits up to the lock-step timeout.
class CycleSchedule {
 public:
  CycleSchedule(const Options& opt, std::uint64_t period_us)
      : lockstep_(opt.lockstep),
        period_us_(period_us),
        window_us_(static_cast<std::uint64_t>(opt.window_us)),
        lockstep_timeout_us_(static_cast<std::uint64_t>(std::lround(1e6 * opt.lockstep_timeout_s))) {}

  hal::Clock& clock() { return lockstep_ ? static_cast<hal::Clock&>(lockstep_clock_) : wall_clock_; }
  const char* name() const { return lockstep_ ? "lockstep" : "wall_clock"; }

  // Starts cycle k; returns the wall-clock deadline for the drives' states.
  std::uint64_t start(std::uint64_t k) {
    if (k == 0) {
      started_us_ = hal::monotonic_now_us();
      t0_us_ = started_us_ + period_us_;
    }
    const std::uint64_t due = t0_us_ + k * period_us_;
    if (lockstep_) {
      lockstep_clock_.set_us(due);
      return hal::monotonic_now_us() + lockstep_timeout_us_;
    }
    hal::sleep_until_us(due);
    return due + window_us_;
  }

  // Wall-clock time since the first cycle started (what --wait-drives bounds, in either schedule).
  double elapsed_s() const { return static_cast<double>(hal::monotonic_now_us() - started_us_) * 1e-6; }

 private:
  bool lockstep_;
  std::uint64_t period_us_, window_us_, lockstep_timeout_us_;
  std::uint64_t started_us_ = 0, t0_us_ = 0;
  hal::PosixClock wall_clock_;
  LockstepClock lockstep_clock_;
};

class StderrLog final : public hal::LogSink {
 public:
  void write_line(const char* line) override { std::fprintf(stderr, "%s\n", line); }
};

inline nlohmann::json histogram_json(const app::Histogram& h) {
  nlohmann::json bins = nlohmann::json::array();
  for (int i = 0; i < app::Histogram::kBins; ++i) bins.push_back(h.bin(i));
  return {{"bin_width_us", h.bin_width_us()}, {"bins", bins}, {"worst_us", h.worst_us()}};
}

template <typename Loop>
nlohmann::json report_json(const Loop& loop, const hal::SocketCanPort& port, const CycleSchedule& schedule,
                           const std::string& realtime_note, long commands) {
  nlohmann::json rejected;
  for (int k = 0; k < static_cast<int>(app::Reject::count); ++k) {
    rejected[app::to_string(static_cast<app::Reject>(k))] = loop.rejected(static_cast<app::Reject>(k));
  }
  const auto& t = loop.timing();
  return {{"state", app::to_string(loop.state())},
          {"fault", app::to_string(loop.fault())},
          {"schedule", schedule.name()},
          {"cycles", loop.cycles()},
          {"commands_sent", commands},
          {"rejected", rejected},
          {"rejected_total", loop.rejected_total()},
          {"stale_joint_cycles", loop.stale_joint_cycles()},
          {"send_failures", loop.send_failures()},
          {"timing",
           {{"period_us", t.config().period_us},
            {"budget_us", t.config().budget_us},
            {"overruns", t.overruns()},
            {"late_cycles", t.late_cycles()},
            {"compute", histogram_json(t.compute())},
            {"lateness", histogram_json(t.lateness())}}},
          {"socket",
           {{"received", port.counters().received},
            {"sent", port.counters().sent},
            {"error_frames", port.counters().error_frames},
            {"send_would_block", port.counters().send_would_block},
            {"ring_overflows", port.counters().ring_overflows}}},
          {"realtime", realtime_note}};
}

// What the loop took from the planner and the perception (--inputs bus), and what it refused, by reason.
template <typename Cell>
nlohmann::json cell_inputs_json(const Cell& cell) {
  nlohmann::json rejected;
  for (int k = 0; k < static_cast<int>(app::CellReject::count); ++k) {
    rejected[app::to_string(static_cast<app::CellReject>(k))] = cell.rejected(static_cast<app::CellReject>(k));
  }
  for (int k = 0; k < static_cast<int>(SetpointReject::count); ++k) {
    rejected[std::string("setpoint_") + to_string(static_cast<SetpointReject>(k))] =
        cell.setpoint_rejected(static_cast<SetpointReject>(k));
  }
  return {{"setpoints_accepted", cell.setpoints_accepted()},
          {"obstacle_updates_accepted", cell.obstacle_updates_accepted()},
          {"rejected", rejected}};
}

// Reads frames until each of the arm's `joints` drives has answered this cycle's SYNC or the deadline passes.
inline bool wait_for_states(hal::SocketCanPort& port, std::uint64_t deadline_us, int joints) {
  static_assert(protocol::kMaxBusJoints < 16, "one bit per joint");
  int answered = 0;
  std::uint16_t seen = 0;
  return port.wait_until(deadline_us, [&](const hal::CanFrame& f) {
    const int j = static_cast<int>(f.id) - protocol::kJointStateBase;
    if (j >= 1 && j <= joints && (seen & (1u << j)) == 0) {
      seen = static_cast<std::uint16_t>(seen | (1u << j));
      ++answered;
    }
    return answered == joints;
  });
}

// A bound on the cycles a stop request may add while frames keep arriving (a babbling bus).
constexpr int kMaxCyclesAfterStop = 100;

// One cycle's computation: from the bus's inputs (`cell`, --inputs bus) or the scenario's path at time t.
template <typename Scalar, typename Loop>
void compute(Loop& loop, typename Loop::Cell* cell, const cell::CellReference& reference, double t, double h) {
  if (cell != nullptr) return loop.finish_cycle(*cell, ScalarTraits<Scalar>::from_double(h));
  loop.finish_cycle(reference.at<Scalar, Loop::Controller::kTaskDim>(t), ScalarTraits<Scalar>::from_double(h));
}

// The cycles, until the path is done, the drives never answered (1), a stop request, or the linger after
// leaving OPERATIONAL has passed. Returns the exit status so far.
template <typename Scalar, typename Loop>
int run_cycles(Loop& loop, typename Loop::Cell* cell, hal::SocketCanPort& port, CycleSchedule& schedule,
               const Options& opt, const cell::CellConfig& sc, long& commands) {
  const double h = 1.0 / opt.rate_hz;
  const long steps = std::lround(sc.path.duration_s * opt.rate_hz);
  const cell::CellReference reference(sc);
  long k_traj = -1, linger_cycles = -1;
  int cycles_after_stop = 0;
  for (std::uint64_t k = 0;; ++k) {
    // A frame received before the stop request may still wait in the port: one more cycle validates it.
    if (g_stop && (!port.frames_waiting() || ++cycles_after_stop > kMaxCyclesAfterStop)) return 0;
    const std::uint64_t deadline = schedule.start(k);
    loop.begin_cycle();
    wait_for_states(port, deadline, Loop::Controller::kJoints);
    const double t = static_cast<double>(k_traj < 0 ? 0 : k_traj) * h;
    compute<Scalar>(loop, cell, reference, t, h);
    ++commands;
    const bool operational = loop.state() == app::LoopState::operational;
    if (k_traj < 0 && operational) k_traj = 0;
    if (k_traj >= 0 && operational && ++k_traj > steps) return 0;
    if (k_traj < 0 && schedule.elapsed_s() > opt.wait_drives_s) {
      std::fprintf(stderr, "ntoa-controller: the drives did not all answer within %.1f s\n", opt.wait_drives_s);
      return 1;
    }
    if (k_traj >= 0 && !operational) {
      if (linger_cycles < 0) linger_cycles = std::lround(opt.linger_s * opt.rate_hz);  // keep commanding zero a while
      if (linger_cycles-- == 0) return 0;
    }
  }
}

template <typename Scalar, int Joints, int TaskDim>
int run(const Options& opt, const cell::CellConfig& sc, const cell::ArmModel<Joints>& model) {
  hal::SocketCanPort port;
  std::string error;
  const hal::CanFilterSpec filters[] = {{protocol::kJointStateBase, 0x7F0},
                                        {protocol::kHeartbeatBase, 0x7F0},
                                        {protocol::kEmergencyBase, 0x7F0},
                                        {protocol::kTaskSetpointId, 0x7FF},
                                        {protocol::kObstacleUpdateId, 0x7FF}};
  const int filter_count = !opt.filter ? 0 : opt.bus_inputs ? 5 : 3;
  if (port.open(opt.can, filters, filter_count, error) != hal::OpenStatus::ok) return usage_error(error);
  std::string rt_note = "normal scheduling (no --realtime)";
  if (opt.realtime > 0) hal::request_realtime(opt.realtime, rt_note);

  const SchemeParams<double> params = sc.loop_params(opt.scheme, opt.rate_hz);
  ObstacleSet<Scalar, cell::kMaxObstacles> obstacles;
  for (const auto& ob : sc.obstacles) obstacles.add(ob.template cast<Scalar>());
  app::LoopConfig config;
  config.timing.period_us = cell::loop_period_us(opt.rate_hz);
  config.timing.budget_us = static_cast<std::uint32_t>(opt.budget_us);
  config.timing.late_after_us = config.timing.period_us / 10;
  CycleSchedule schedule(opt, config.timing.period_us);
  cell::ArmLoop<Scalar, Joints, TaskDim> loop(port, schedule.clock());
  StderrLog log;
  loop.attach(log);
  const ConfigStatus status =
      loop.configure(model.template cast<Scalar>(), params.template cast<Scalar>(), obstacles, config);
  if (status == ConfigStatus::invalid_loop_config) {
    return usage_error(std::string("the loop's configuration was refused: ") + app::to_string(loop.refused_field()));
  }
  if (status != ConfigStatus::ok)
    return usage_error(std::string("the scenario's controller configuration was refused: ") + to_string(status));
  // The vcan suite waits for this line: the socket is open from here on.
  std::fprintf(stderr, "ntoa-controller: %s on %s at %.0f Hz (%s, %s); %s\n", sc.name.c_str(), opt.can.c_str(),
               opt.rate_hz, to_string(opt.scalar), opt.lockstep ? "lock-step" : "wall clock", rt_note.c_str());
  long commands = 0;
  using Cell = typename decltype(loop)::Cell;
  std::optional<Cell> cell;
  if (opt.bus_inputs) cell.emplace(cell::bus_input_policy<Scalar>(sc, true));
  int exit_code = run_cycles<Scalar>(loop, cell ? &*cell : nullptr, port, schedule, opt, sc, commands);
  if (exit_code == 0 && loop.state() != app::LoopState::operational) exit_code = 3;
  nlohmann::json report = report_json(loop, port, schedule, rt_note, commands);
  if (cell) report["cell_inputs"] = cell_inputs_json(*cell);
  std::fprintf(stderr, "ntoa-controller: %s, fault %s, %llu cycles, %u frames rejected, %u overruns, %u late cycles\n",
               app::to_string(loop.state()), app::to_string(loop.fault()),
               static_cast<unsigned long long>(loop.cycles()), loop.rejected_total(), loop.overruns(),
               loop.timing().late_cycles());
  if (!opt.report.empty()) {
    std::ofstream out(opt.report);
    if (!(out << report.dump(2) << "\n")) return usage_error("cannot write the report '" + opt.report + "'");
  }
  return exit_code;
}

template <int Joints>
int run_arm(const Options& opt, const cell::CellConfig& sc, const cell::ArmModel<Joints>& model) {
  return cell::visit_task(sc.task, [&](auto task) {
    constexpr int kTaskDim = decltype(task)::value;
    switch (opt.scalar) {
      case ScalarKind::double_: return run<double, Joints, kTaskDim>(opt, sc, model);
      case ScalarKind::float_: return run<float, Joints, kTaskDim>(opt, sc, model);
      case ScalarKind::fixed: return run<Q32, Joints, kTaskDim>(opt, sc, model);
      case ScalarKind::count: break;
    }
    return 2;
  });
}

}  // namespace ntoa::controller
