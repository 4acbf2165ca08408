// ntoa-controller: the firmware's control-loop application on the Linux HAL (SocketCAN + POSIX clock),
// the way it runs on a Linux controller box; built on firmware/, hal/ and apps/ only (no simulator code). It
// reads its cell (robot, start, desired circle, obstacles, gains: apps/cell) from `point`, `window` or a
// scenario file, whose simulation-only fields it ignores. It plays the desired path, runs one cycle per
// period (SYNC, wait for the drives' states up to a window, compute, command), and writes its counters and
// timing report as JSON on exit, on SIGINT / SIGTERM, or when the path ends.
// The state window (drives' answers) defaults to 60 % of the period, the compute budget to 30 %.
// --lockstep: each cycle starts when the previous one has ended, waits until all seven drives have answered
// its SYNC (or --lockstep-timeout, 0.5 s of wall clock, has passed: a silent drive still goes stale), and the
// loop's clock advances exactly one period per cycle; what the loop does then depends on the frames alone,
// not on how fast or how busy the machine is (the vcan suite's checks run so).
// On SIGINT / SIGTERM the loop stops at a cycle boundary once every frame received before the signal has
// been validated and counted, then writes its report.
//   ntoa-controller --can IF --scenario point|window|FILE [--scheme mvn|lee-buss|ntoa] [--scalar double|float|fixed]
//                   [--rate HZ] [--window-us US] [--budget-us US] [--linger S] [--wait-drives S] [--realtime PRIO]
//                   [--lockstep [--lockstep-timeout S]] [--filter] [--report FILE.json]
// Exit: 0 path completed in OPERATIONAL, 3 ended in SAFE_STOP or FAULT (reported), 1 the drives never
// answered, 2 bad input or the CAN interface cannot be used (one line on stderr).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/cell/cell_config.hpp"
#include "ntoa/cli/cli_support.hpp"
#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/hal/posix_clock.hpp"
#include "ntoa/hal/socketcan_port.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/scalar/scalar_kind.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

int usage_error(const std::string& message) {
  std::fprintf(stderr, "ntoa-controller: %s\n", message.c_str());
  return 2;
}

// The fastest loop this program runs: a 100 us period (the timing report counts whole microseconds).
constexpr double kMaxRateHz = 10000.0;

struct Options {
  std::string can, scenario, report;
  ntoa::SchemeKind scheme = ntoa::SchemeKind::ntoa;
  ntoa::ScalarKind scalar = ntoa::ScalarKind::double_;
  double rate_hz = 1000.0;
  double window_us = -1, budget_us = -1, linger_s = 1.0, wait_drives_s = 10.0;  // window, budget: 60 %, 30 % of the period
  double lockstep_timeout_s = 0.5;
  int realtime = 0;
  bool filter = false, lockstep = false;
};

// The loop's clock in lock-step: exactly one period per cycle and nothing in between, so the loop sees no
// lateness and no compute time, and neither can trip an overrun however busy the machine is.
// Final, never deleted through Clock (hal/README.md: the HAL has no virtual destructors).
class LockstepClock final : public ntoa::hal::Clock {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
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

  ntoa::hal::Clock& clock() { return lockstep_ ? static_cast<ntoa::hal::Clock&>(lockstep_clock_) : wall_clock_; }
  const char* name() const { return lockstep_ ? "lockstep" : "wall_clock"; }

  // Starts cycle k; returns the wall-clock deadline for the drives' states.
  std::uint64_t start(std::uint64_t k) {
    if (k == 0) {
      started_us_ = ntoa::hal::monotonic_now_us();
      t0_us_ = started_us_ + period_us_;
    }
    const std::uint64_t due = t0_us_ + k * period_us_;
    if (lockstep_) {
      lockstep_clock_.set_us(due);
      return ntoa::hal::monotonic_now_us() + lockstep_timeout_us_;
    }
    ntoa::hal::sleep_until_us(due);
    return due + window_us_;
  }

  // Wall-clock time since the first cycle started (what --wait-drives bounds, in either schedule).
  double elapsed_s() const { return static_cast<double>(ntoa::hal::monotonic_now_us() - started_us_) * 1e-6; }

 private:
  bool lockstep_;
  std::uint64_t period_us_, window_us_, lockstep_timeout_us_;
  std::uint64_t started_us_ = 0, t0_us_ = 0;
  ntoa::hal::PosixClock wall_clock_;
  LockstepClock lockstep_clock_;
};

class StderrLog final : public ntoa::hal::LogSink {
 public:
  void write_line(const char* line) override { std::fprintf(stderr, "%s\n", line); }
};

nlohmann::json histogram_json(const ntoa::app::Histogram& h) {
  nlohmann::json bins = nlohmann::json::array();
  for (int i = 0; i < ntoa::app::Histogram::kBins; ++i) bins.push_back(h.bin(i));
  return {{"bin_width_us", h.bin_width_us()}, {"bins", bins}, {"worst_us", h.worst_us()}};
}

template <typename Loop>
nlohmann::json report_json(const Loop& loop, const ntoa::hal::SocketCanPort& port, const CycleSchedule& schedule,
                           const std::string& realtime_note, long commands) {
  nlohmann::json rejected;
  for (int k = 0; k < static_cast<int>(ntoa::app::Reject::count); ++k) {
    rejected[ntoa::app::to_string(static_cast<ntoa::app::Reject>(k))] = loop.rejected(static_cast<ntoa::app::Reject>(k));
  }
  const auto& t = loop.timing();
  return {{"state", ntoa::app::to_string(loop.state())},
          {"fault", ntoa::app::to_string(loop.fault())},
          {"schedule", schedule.name()},
          {"cycles", loop.cycles()},
          {"commands_sent", commands},
          {"rejected", rejected},
          {"rejected_total", loop.rejected_total()},
          {"stale_joint_cycles", loop.stale_joint_cycles()},
          {"send_failures", loop.send_failures()},
          {"timing", {{"period_us", t.config().period_us}, {"budget_us", t.config().budget_us}, {"overruns", t.overruns()},
                      {"late_cycles", t.late_cycles()}, {"compute", histogram_json(t.compute())}, {"lateness", histogram_json(t.lateness())}}},
          {"socket", {{"received", port.counters().received}, {"sent", port.counters().sent}, {"error_frames", port.counters().error_frames},
                      {"send_would_block", port.counters().send_would_block}, {"ring_overflows", port.counters().ring_overflows}}},
          {"realtime", realtime_note}};
}

// Reads frames until each of the seven drives has answered this cycle's SYNC or the deadline passes.
bool wait_for_states(ntoa::hal::SocketCanPort& port, std::uint64_t deadline_us) {
  int answered = 0;
  std::uint8_t seen = 0;
  return port.wait_until(deadline_us, [&](const ntoa::hal::CanFrame& f) {
    const int j = static_cast<int>(f.id) - ntoa::protocol::kJointStateBase;
    if (j >= 1 && j <= 7 && (seen & (1u << j)) == 0) {
      seen = static_cast<std::uint8_t>(seen | (1u << j));
      ++answered;
    }
    return answered == 7;
  });
}

// A bound on the cycles a stop request may add while frames keep arriving (a babbling bus).
constexpr int kMaxCyclesAfterStop = 100;

// The cycles, until the path is done, the drives never answered (1), a stop request, or the linger after
// leaving OPERATIONAL has passed. Returns the exit status so far.
template <typename Scalar, typename Loop>
int run_cycles(Loop& loop, ntoa::hal::SocketCanPort& port, CycleSchedule& schedule, const Options& opt, const ntoa::cell::CellConfig& sc,
               long& commands) {
  const double h = 1.0 / opt.rate_hz;
  const long steps = std::lround(sc.path.duration_s * opt.rate_hz);
  long k_traj = -1, linger_cycles = -1;
  int cycles_after_stop = 0;
  for (std::uint64_t k = 0;; ++k) {
    // A frame received before the stop request may still wait in the port: one more cycle validates it.
    if (g_stop && (!port.frames_waiting() || ++cycles_after_stop > kMaxCyclesAfterStop)) return 0;
    const std::uint64_t deadline = schedule.start(k);
    loop.begin_cycle();
    wait_for_states(port, deadline);
    const double t = static_cast<double>(k_traj < 0 ? 0 : k_traj) * h;
    loop.finish_cycle(ntoa::scalar_cast<Scalar>(sc.path.position_m(t)), ntoa::scalar_cast<Scalar>(sc.path.velocity_mps(t)),
                      ntoa::ScalarTraits<Scalar>::from_double(h));
    ++commands;
    const bool operational = loop.state() == ntoa::app::LoopState::operational;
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

template <typename Scalar>
int run(const Options& opt, const ntoa::cell::CellConfig& sc) {
  using namespace ntoa;
  hal::SocketCanPort port;
  std::string error;
  const hal::CanFilterSpec filters[] = {{protocol::kJointStateBase, 0x7F0}, {protocol::kHeartbeatBase, 0x7F0}, {protocol::kEmergencyBase, 0x7F0}};
  if (port.open(opt.can, filters, opt.filter ? 3 : 0, error) != hal::OpenStatus::ok) return usage_error(error);
  std::string rt_note = "normal scheduling (no --realtime)";
  if (opt.realtime > 0) hal::request_realtime(opt.realtime, rt_note);

  SchemeParams<double> params = SchemeParams<double>::of_kind(opt.scheme, sc.kp, sc.ki, sc.kappa, sc.escape);
  params.keep_joint_limits = sc.keep_joint_limits;
  map_gains_to_sampled_loop(params.kp, params.ki, 1.0 / opt.rate_hz);
  ObstacleSet<Scalar, cell::kMaxObstacles> obstacles;
  for (const auto& ob : sc.obstacles) obstacles.add(ob.template cast<Scalar>());
  app::LoopConfig config;
  config.timing.period_us = static_cast<std::uint32_t>(std::lround(1e6 / opt.rate_hz));
  config.timing.budget_us = static_cast<std::uint32_t>(opt.budget_us);
  config.timing.late_after_us = config.timing.period_us / 10;
  CycleSchedule schedule(opt, config.timing.period_us);
  app::ControlLoop<ntoa::RobotModel<Scalar, 7, 4>, cell::kMaxObstacles> loop(port, schedule.clock());
  StderrLog log;
  loop.attach(log);
  const ConfigStatus status = loop.configure(sc.bus_model().template cast<Scalar>(), params.template cast<Scalar>(), obstacles, config);
  if (status == ConfigStatus::invalid_loop_config) {
    return usage_error(std::string("the loop's configuration was refused: ") + app::to_string(loop.refused_field()));
  }
  if (status != ConfigStatus::ok) return usage_error(std::string("the scenario's controller configuration was refused: ") + to_string(status));
  // The vcan suite waits for this line: the socket is open from here on.
  std::fprintf(stderr, "ntoa-controller: %s on %s at %.0f Hz (%s, %s); %s\n", sc.name.c_str(), opt.can.c_str(), opt.rate_hz,
               to_string(opt.scalar), opt.lockstep ? "lock-step" : "wall clock", rt_note.c_str());
  long commands = 0;
  int exit_code = run_cycles<Scalar>(loop, port, schedule, opt, sc, commands);
  if (exit_code == 0 && loop.state() != app::LoopState::operational) exit_code = 3;
  const nlohmann::json report = report_json(loop, port, schedule, rt_note, commands);
  std::fprintf(stderr, "ntoa-controller: %s, fault %s, %llu cycles, %u frames rejected, %u overruns, %u late cycles\n",
               ntoa::app::to_string(loop.state()), ntoa::app::to_string(loop.fault()), static_cast<unsigned long long>(loop.cycles()),
               loop.rejected_total(), loop.overruns(), loop.timing().late_cycles());
  if (!opt.report.empty()) {
    std::ofstream out(opt.report);
    if (!(out << report.dump(2) << "\n")) return usage_error("cannot write the report '" + opt.report + "'");
  }
  return exit_code;
}

constexpr int kRunProgram = -1;  // parse_arguments: the options are complete, run

void add_options(CLI::App& app, Options& opt) {
  app.add_option("--can", opt.can, "the CAN interface (vcan0, can0)")->required();
  app.add_option("--scenario", opt.scenario, "point, window or a scenario file: the robot, obstacles, gains and desired path")->required();
  ntoa::cli::add_scheme_option(app, opt.scheme);
  ntoa::cli::add_scalar_option(app, opt.scalar);
  app.add_option("--rate", opt.rate_hz, "control rate in Hz (default 1000)")->check(ntoa::cli::number_in(1.0, kMaxRateHz));
  app.add_option("--window-us", opt.window_us, "wall clock: how long to wait for the drives' states (default 60 % of the period)")
      ->check(ntoa::cli::number_in(0, 1e6));
  app.add_option("--budget-us", opt.budget_us, "the compute budget (default 30 % of the period)")->check(ntoa::cli::number_in(1, 1e6));
  app.add_option("--linger", opt.linger_s, "seconds to keep commanding zero after leaving OPERATIONAL (default 1)")
      ->check(ntoa::cli::number_in(0, 3600));
  app.add_option("--wait-drives", opt.wait_drives_s, "seconds to wait for every drive at start-up (default 10)")
      ->check(ntoa::cli::number_in(0, 600));
  app.add_option("--realtime", opt.realtime, "SCHED_FIFO priority 1..99")->check(CLI::Range(1, 99));
  app.add_flag("--lockstep", opt.lockstep, "each cycle waits for all seven states; the loop's clock advances one period per cycle");
  app.add_option("--lockstep-timeout", opt.lockstep_timeout_s, "lock-step: the longest wait for the states in s (default 0.5)")
      ->check(ntoa::cli::number_in(1e-3, 60.0));
  app.add_flag("--filter", opt.filter, "kernel CAN filters: receive only the drives' frames");
  app.add_option("--report", opt.report, "the counters and timing report as JSON")->check(ntoa::cli::writable_file());
}

// Fills `opt` from the command line; returns kRunProgram or the exit status (help, bad input).
int parse_arguments(int argc, char** argv, Options& opt) {
  CLI::App app("ntoa-controller: the firmware's control loop on a SocketCAN interface (docs/vcan.md)", "ntoa-controller");
  ntoa::cli::strict_options(app);
  app.footer("Exit status: 0 path completed in OPERATIONAL, 3 ended in SAFE_STOP or FAULT, 1 the drives never answered, 2 bad input "
             "or the CAN interface cannot be used.");
  add_options(app, opt);
  if (const int status = ntoa::cli::parse(app, argc, argv); status >= 0) return status;
  if (app.count("--lockstep-timeout") > 0 && !opt.lockstep) return usage_error("--lockstep-timeout needs --lockstep");
  const double period_us = 1e6 / opt.rate_hz;
  if (opt.window_us < 0) opt.window_us = 0.6 * period_us;
  if (opt.budget_us < 0) opt.budget_us = 0.3 * period_us;
  if (opt.window_us >= period_us) return usage_error("--window-us must be shorter than the period");
  return kRunProgram;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  const int parsed = parse_arguments(argc, argv, opt);
  if (parsed != kRunProgram) return parsed;
  ntoa::cell::CellConfig sc;
  std::string error;
  if (!ntoa::cell::resolve_cell(opt.scenario, sc, error)) return usage_error(error);
  if (!sc.bus_arm_refusal().empty()) return usage_error(sc.bus_arm_refusal());
  if (sc.task != ntoa::cell::TaskKind::position) return usage_error("task: the controller carries the position task so far");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  switch (opt.scalar) {
    case ntoa::ScalarKind::double_: return run<double>(opt, sc);
    case ntoa::ScalarKind::float_: return run<float>(opt, sc);
    case ntoa::ScalarKind::fixed: return run<ntoa::Q32>(opt, sc);
  }
  return 2;
}
