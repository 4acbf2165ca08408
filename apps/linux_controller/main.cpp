// SPDX-License-Identifier: Apache-2.0
// ntoa-controller: the firmware's control-loop application on the Linux HAL (SocketCAN + POSIX clock),
// the way it runs on a Linux controller box; built on firmware/, hal/ and apps/ only (no simulator code). It
// reads its cell (robot, start, desired circle, obstacles, gains: apps/cell) from `point`, `window`, a cell scene or a
// scenario file, whose simulation-only fields it ignores. It plays the desired path, runs one cycle per
// period (SYNC, wait for the drives' states up to a window, compute, command), and writes its counters and
// timing report as JSON on exit, on SIGINT / SIGTERM, or when the path ends.
// The state window (drives' answers) defaults to 60 % of the period, the compute budget to 30 %.
// --lockstep: each cycle starts when the previous one has ended, waits until all the arm's drives have answered
// its SYNC (or --lockstep-timeout, 0.5 s of wall clock, has passed: a silent drive still goes stale), and the
// loop's clock advances exactly one period per cycle; what the loop does then depends on the frames alone,
// not on how fast or how busy the machine is (the vcan suite's checks run so).
// On SIGINT / SIGTERM the loop stops at a cycle boundary once every frame received before the signal has
// been validated and counted, then writes its report.
//   ntoa-controller --can IF --scenario point|window|CELL_SCENE|FILE [--scheme mvn|lee-buss|ntoa] [--scalar double|float|fixed]
//                   [--rate HZ] [--window-us US] [--budget-us US] [--linger S] [--wait-drives S] [--realtime PRIO]
//                   [--lockstep [--lockstep-timeout S]] [--filter] [--inputs scenario|bus] [--report FILE.json]
// --inputs bus: the path from the planner's TASK_SETPOINT frames, each obstacle of the scenario (its slot)
// from the perception's OBSTACLE_UPDATE frames, judged by the staleness policy (docs/protocol.md).
// Exit: 0 path completed in OPERATIONAL, 3 ended in SAFE_STOP or FAULT (reported), 1 the drives never
// answered, 2 bad input or the CAN interface cannot be used (one line on stderr).
#include <csignal>
#include <cstdio>
#include <string>

#include "controller.hpp"
#include "ntoa/cli/cli_support.hpp"

namespace ntoa::controller {

std::atomic<bool> g_stop{false};

int usage_error(const std::string& message) {
  std::fprintf(stderr, "ntoa-controller: %s\n", message.c_str());
  return 2;
}

}  // namespace ntoa::controller

namespace {

using ntoa::cell::MaybeRefusal;
using ntoa::controller::Options;
using ntoa::controller::usage_error;

extern "C" void on_signal(int) { ntoa::controller::g_stop = true; }

constexpr int kRunProgram = -1;  // parse_arguments: the options are complete, run

void add_options(CLI::App& app, Options& opt) {
  app.add_option("--can", opt.can, "the CAN interface (vcan0, can0)")->required();
  app.add_option("--scenario", opt.scenario,
                 "point, window, a cell scene (pa10_moving_point, pa10_crossing_sphere, panda_moving_point, "
                 "panda_crossing_sphere) or a scenario file: the robot, obstacles, gains and desired path")
      ->required();
  ntoa::cli::add_scheme_option(app, opt.scheme);
  ntoa::cli::add_scalar_option(app, opt.scalar);
  app.add_option("--rate", opt.rate_hz, "control rate in Hz (default 1000)")
      ->check(ntoa::cli::number_in(1.0, ntoa::controller::kMaxRateHz));
  app.add_option("--window-us", opt.window_us,
                 "wall clock: how long to wait for the drives' states (default 60 % of the period)")
      ->check(ntoa::cli::number_in(0, 1e6));
  app.add_option("--budget-us", opt.budget_us, "the compute budget (default 30 % of the period)")
      ->check(ntoa::cli::number_in(1, 1e6));
  app.add_option("--linger", opt.linger_s, "seconds to keep commanding zero after leaving OPERATIONAL (default 1)")
      ->check(ntoa::cli::number_in(0, 3600));
  app.add_option("--wait-drives", opt.wait_drives_s, "seconds to wait for every drive at start-up (default 10)")
      ->check(ntoa::cli::number_in(0, 600));
  app.add_option("--realtime", opt.realtime, "SCHED_FIFO priority 1..99")->check(CLI::Range(1, 99));
  app.add_flag(
      "--lockstep", opt.lockstep,
      "each cycle waits for the states of all the arm's drives; the loop's clock advances one period per cycle");
  app.add_option("--lockstep-timeout", opt.lockstep_timeout_s,
                 "lock-step: the longest wait for the states in s (default 0.5)")
      ->check(ntoa::cli::number_in(1e-3, 60.0));
  app.add_flag("--filter", opt.filter,
               "kernel CAN filters: receive only the drives' frames (and the cell's, with --inputs bus)");
  app.add_option("--inputs", opt.inputs,
                 "scenario (default): the path and obstacles of the scenario; bus: the path from TASK_SETPOINT "
                 "frames, each obstacle of the scenario (a slot) from OBSTACLE_UPDATE frames")
      ->check(CLI::IsMember({"scenario", "bus"}));
  app.add_option("--report", opt.report, "the counters and timing report as JSON")->check(ntoa::cli::writable_file());
}

// Fills `opt` from the command line; returns kRunProgram or the exit status (help, bad input).
int parse_arguments(int argc, char** argv, Options& opt) {
  CLI::App app("ntoa-controller: the firmware's control loop on a SocketCAN interface (docs/vcan.md)",
               "ntoa-controller");
  ntoa::cli::strict_options(app);
  app.footer(
      "Exit status: 0 path completed in OPERATIONAL, 3 ended in SAFE_STOP or FAULT, 1 the drives never answered, 2 bad "
      "input "
      "or the CAN interface cannot be used.");
  add_options(app, opt);
  if (const int status = ntoa::cli::parse(app, argc, argv); status >= 0) return status;
  opt.bus_inputs = opt.inputs == "bus";
  if (app.count("--lockstep-timeout") > 0 && !opt.lockstep) return usage_error("--lockstep-timeout needs --lockstep");
  const double period_us = 1e6 / opt.rate_hz;
  if (opt.window_us < 0) opt.window_us = 0.6 * period_us;
  if (opt.budget_us < 0) opt.budget_us = 0.3 * period_us;
  if (opt.window_us >= period_us) return usage_error("--window-us must be shorter than the period");
  return kRunProgram;
}

// --inputs bus takes the obstacles a frame can describe: nullopt, or the obstacle's refusal found in
// "--inputs bus".
MaybeRefusal bus_inputs_refusal(const Options& opt, const ntoa::cell::CellConfig& sc) {
  if (!opt.bus_inputs) return std::nullopt;
  if (const MaybeRefusal refusal = sc.unreportable_obstacle_refusal()) return refusal->within("--inputs bus");
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  const int parsed = parse_arguments(argc, argv, opt);
  if (parsed != kRunProgram) return parsed;
  ntoa::cell::CellConfig sc;
  std::string error;
  if (!ntoa::cell::resolve_cell(opt.scenario, sc, error)) return usage_error(error);
  if (const MaybeRefusal task = sc.null_space_refusal(sc.loop_params(opt.scheme, opt.rate_hz).uses_escape()))
    return usage_error(task->message());
  if (const MaybeRefusal rate = sc.bus_rate_refusal(opt.rate_hz, "--rate")) return usage_error(rate->message());
  if (const MaybeRefusal inputs = bus_inputs_refusal(opt, sc)) return usage_error(inputs->message());
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return sc.visit_arm([&](const auto& model) { return ntoa::controller::run_arm(opt, sc, model); });
}
