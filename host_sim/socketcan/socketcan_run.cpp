// SPDX-License-Identifier: Apache-2.0
// The drives and the plant on a SocketCAN interface. One socket carries all of the arm's drives (the frames of
// the bus reach them in one ordered stream, as on a real cable); every SYNC first moves the plant by one
// period with the commands in force, then the drives answer it with their new positions. The command of a
// period is judged (unsafe-command rules of the fault injector) and observed as it arrives.
#include <cstdio>

#include "bus/bus_run.hpp"
#include "bus/cell_nodes.hpp"
#include "ntoa/hal/posix_clock.hpp"
#include "ntoa/hal/socketcan_port.hpp"

namespace ntoa::sim {

namespace {

constexpr int kControllerNode = 0;

// Sends on the shared socket and shows each drive's frame to the injector (which tracks deliveries).
class JudgedPort final : public hal::CanPort {
 public:
  JudgedPort(hal::SocketCanPort& port, FaultInjector& injector, int joints)
      : port_(port), injector_(injector), joints_(joints) {}
  hal::CanStatus send(const hal::CanFrame& f) override {
    int ticks = 0;
    const int joint = static_cast<int>(f.id) - protocol::kJointStateBase;
    if (joint >= 1 && joint <= joints_) injector_.on_send(joint, f, ticks);
    return port_.send(f);
  }
  hal::CanStatus receive(hal::CanFrame&) override { return hal::CanStatus::would_block; }  // the runner reads
  hal::BusState bus_state() const override { return port_.bus_state(); }

 private:
  hal::SocketCanPort& port_;
  FaultInjector& injector_;
  int joints_;
};

// One run's state: the drives on the shared socket, the judge, the trajectory step and the timing record.
template <typename Model, int TaskDim>
struct SocketRun {
  static constexpr int J = Model::kJoints;
  SocketRun(const Scenario& sc_, const RunOptions& o, const NoiseSpec& noise_, const SchemeParams<double>& params,
            const Model& model_, Monitor<Model>& m_, RunResult& r_, hal::SocketCanPort& socket)
      : sc(sc_),
        noise(noise_),
        m(m_),
        r(r_),
        model(model_),
        faults(o.faults),
        injector(faults, kControllerNode, model.joint_velocity_max_radps, app::LoopConfig{}.max_missed_cycles),
        port(socket, injector, J),
        cell_nodes(sc_, faults, o.rate_hz, port),
        observer(sc_, model, params),
        h(1.0 / o.rate_hz),
        steps(std::lround(sc_.path.duration_s * o.rate_hz)),
        silenced(faults.silences.size(), false) {
    drives.reserve(J);
    for (int j = 0; j < J; ++j) {
      DriveConfig dc = o.drive;
      dc.arm_joints = J;
      dc.velocity_limit_radps = model.joint_velocity_max_radps(j);
      drives.emplace_back(j + 1, port, sc.theta0_rad(j), dc);
      drives.back().boot();
    }
  }

  bool finished() const { return k_traj > steps; }

  // A SYNC first moves the plant by one period with the commands in force, then the drives answer it.
  void on_sync(const hal::CanFrame& f) {
    const double t = static_cast<double>(k_traj) * h;
    if (syncs > 0) {
      const Vector<double, J> d =
          joint_disturbance<TaskDim>(model, drive_positions<J>(drives), noise.at(t > h ? t - h : 0.0));
      for (int j = 0; j < J; ++j) drives[static_cast<std::size_t>(j)].advance(h, d(j));
      if (f.timestamp_us > last_sync_ts && last_sync_ts > 0)
        r.bus.sync_period_us.push_back(static_cast<double>(f.timestamp_us - last_sync_ts));
    }
    if (command_pending) ++r.bus.late_commands;
    last_sync_ts = f.timestamp_us;
    ++syncs;
    for (std::size_t i = 0; i < silenced.size(); ++i) {
      if (!silenced[i] && t >= faults.silences[i].second) {
        silenced[i] = true;
        drives[static_cast<std::size_t>(faults.silences[i].first - 1)].set_silent(true);
        injector.count_silence();
      }
    }
    int ticks = 0;
    injector.on_send(kControllerNode, f, ticks);          // the judge counts SYNC cycles (sample ages)
    cell_nodes.send(controller_cycle(f), t, k_traj > 0);  // the planner once a command said OPERATIONAL
    for (auto& d : drives) d.handle(f);
    command_pending = true;
  }

  // The controller's cycle count of a SYNC, extended from the low byte it carries (the cell's frames name it).
  long controller_cycle(const hal::CanFrame& f) {
    const auto low = static_cast<std::uint8_t>(f.length > 2 ? f.data[2] : 0);
    cycle = syncs == 1 ? low : cycle + ((low - last_cycle_byte) & 0xFF);
    last_cycle_byte = low;
    return cycle;
  }

  // The command of a period is judged and observed as it arrives; false ends the run.
  bool on_command(const hal::CanFrame& f) {
    int ticks = 0;
    injector.on_send(kControllerNode, f, ticks);
    for (auto& d : drives) d.handle(f);
    if (command_pending && f.timestamp_us >= last_sync_ts)
      r.bus.response_latency_us.push_back(static_cast<double>(f.timestamp_us - last_sync_ts));
    command_pending = false;
    const double t = static_cast<double>(k_traj) * h;
    const std::uint8_t state = protocol::joint_command_controller_state(f.data);
    const bool operational = state == static_cast<std::uint8_t>(app::LoopState::operational);
    if (!operational && k_traj == 0) return true;  // still starting up
    if (!operational && r.bus.safe_stop_at_s < 0) {
      r.bus.safe_stop_at_s = t;
      r.bus.final_state = state == static_cast<std::uint8_t>(app::LoopState::fault) ? "fault" : "safe_stop";
      m.expect_tracking(false);
    }
    const Vector<double, J> theta = drive_positions<J>(drives);
    if (!m.observe(t, observer.at(t, theta), theta)) return false;
    r.steps = ++k_traj;
    return true;
  }

  void on_controller_state(const hal::CanFrame& f) {
    if (f.length != protocol::kControllerStateBytes) return;
    std::uint8_t p[protocol::kControllerStateBytes];
    for (std::size_t i = 0; i < sizeof p; ++i) p[i] = f.data[i];
    const protocol::ControllerStateWire w = protocol::decode_controller_state(p);
    if (w.fault < app::kFaultReasonNames.size())
      r.bus.fault_reason = app::to_string(static_cast<app::FaultReason>(w.fault));
  }

  // Every frame waiting on the socket, in bus order; false when the run is over.
  bool drain(hal::SocketCanPort& socket, std::uint64_t& last_frame) {
    hal::CanFrame f;
    while (socket.receive(f) == hal::CanStatus::ok) {
      last_frame = hal::monotonic_now_us();
      if (f.id == protocol::kSyncId) {
        on_sync(f);
      } else if (f.id == protocol::kJointCommandId) {
        if (!on_command(f)) return false;
      } else if (f.id == protocol::kControllerStateId) {
        on_controller_state(f);
      } else {
        for (auto& d : drives) d.handle(f);
      }
    }
    return true;
  }

  const Scenario& sc;
  const NoiseSpec& noise;
  Monitor<Model>& m;
  RunResult& r;
  const Model& model;
  FaultSpec faults;
  FaultInjector injector;
  JudgedPort port;
  CellNodes cell_nodes;
  std::vector<DriveEmulator> drives;
  const TruthObserver<Model, TaskDim> observer;
  const double h;
  const long steps;
  std::vector<bool> silenced;
  long k_traj = 0, syncs = 0, cycle = 0;
  std::uint8_t last_cycle_byte = 0;
  std::uint64_t last_sync_ts = 0;
  bool command_pending = false;  // a SYNC was answered, its command not yet seen
};

}  // namespace

template <typename Model, int TaskDim>
void run_over_socketcan(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise,
                        const SchemeParams<double>& params, const Model& model, Monitor<Model>& m, RunResult& r) {
  r.bus.used = true;
  r.bus.kind = "socketcan";
  const hal::CanFilterSpec filters[] = {{protocol::kNmtId, 0x7FF},
                                        {protocol::kSyncId, 0x7FF},
                                        {protocol::kJointCommandId, 0x7FF},
                                        {protocol::kControllerStateId, 0x7FF}};
  hal::SocketCanPort socket;
  std::string error;
  if (socket.open(o.can_interface, filters, 4, error) != hal::OpenStatus::ok) {
    r.bus.open_error = error;
    r.failed = true;
    r.outcome = Outcome::diverged;
    r.reason = error;
    return;
  }
  SocketRun<Model, TaskDim> run(sc, o, noise, params, model, m, r, socket);
  r.bus.period_us = 1e6 * run.h;
  r.bus.latency_budget_us = 1e6 * run.h;  // a command must arrive within its own period
  std::uint64_t last_frame = hal::monotonic_now_us();
  std::fprintf(stderr, "ntoa-sim: drives on %s, waiting for the controller's SYNC\n", o.can_interface.c_str());
  while (!run.finished()) {
    const std::uint64_t now = hal::monotonic_now_us();
    const double idle_s = static_cast<double>(now - last_frame) * 1e-6;
    if (idle_s > (run.syncs == 0 ? 10 * o.idle_timeout_s : o.idle_timeout_s)) {
      if (r.bus.safe_stop_at_s >= 0) break;  // the controller stopped the arm, then ended: a complete run
      m.fail(static_cast<double>(run.k_traj) * run.h,
             run.syncs == 0 ? "no SYNC from a controller on the bus" : "the controller went quiet");
      break;
    }
    if (!socket.wait_until(now + 100000, [](const hal::CanFrame&) { return true; })) continue;
    if (!run.drain(socket, last_frame)) break;
  }
  r.evaluations = r.steps;
  DriveCounters drives_total;
  for (const auto& d : run.drives) drives_total += d.counters();
  fill_drive_report(r.bus, run.injector, drives_total);
  if (r.bus.final_state.empty()) r.bus.final_state = "operational";
  r.bus.frames_sent = static_cast<long>(socket.counters().sent);
  if (run.cell_nodes.planner() || run.cell_nodes.perception()) {
    r.bus.setpoints_sent = run.cell_nodes.setpoints_sent();
    r.bus.obstacle_updates_sent = run.cell_nodes.obstacle_updates_sent();
  }
  if (r.bus.unsafe_commands > 0 && !r.failed) {
    m.fail(r.final_time_s, std::to_string(r.bus.unsafe_commands) + " unsafe command(s) sent",
           Outcome::safety_violation);
  }
}

#define NTOA_SOCKETCAN_RUN(JOINTS, TASK)                                                 \
  template void run_over_socketcan<cell::ArmModel<JOINTS>, TASK>(                        \
      const Scenario&, const RunOptions&, const NoiseSpec&, const SchemeParams<double>&, \
      const cell::ArmModel<JOINTS>&, Monitor<cell::ArmModel<JOINTS>>&, RunResult&);
#define NTOA_SOCKETCAN_RUNS(JOINTS) NTOA_SOCKETCAN_RUN(JOINTS, kPositionTask) NTOA_SOCKETCAN_RUN(JOINTS, kPoseTask)
NTOA_SOCKETCAN_RUNS(6)
NTOA_SOCKETCAN_RUNS(7)
NTOA_SOCKETCAN_RUNS(8)
#undef NTOA_SOCKETCAN_RUNS
#undef NTOA_SOCKETCAN_RUN

}  // namespace ntoa::sim
