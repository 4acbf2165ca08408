// SPDX-License-Identifier: Apache-2.0
// ntoa-sim: the host simulator's command line (`ntoa-sim run --help`, `ntoa-sim reproduce --help`).
// Exit status: 0 the run's outcome is ok, 1 it is not (the reason in the summary and the JSON), 2 bad input.
// The summary goes to stdout, or to stderr when the JSON does (--json -), so stdout is pure JSON then.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>

#include "ntoa/cli/cli_support.hpp"
#include "ntoa/hal/posix_clock.hpp"
#include "ntoa/sim/report.hpp"
#include "experiments/reproduce.hpp"

namespace {

using namespace ntoa;
using cell::MaybeRefusal;
using cell::Refusal;
using sim::Mode;

struct RunCli {
  std::string scenario, csv, json, plot, silence, can;
  sim::RunOptions o;
  sim::Bus bus = sim::Bus::direct;
  std::uint64_t seed = 1, fault_seed = 1;
  double lag_s = 0;
  int realtime = 0;
  sim::NoiseKind noise = sim::NoiseKind::zero;
  AvoidanceMode avoidance = AvoidanceMode::escape;
  CLI::App* app = nullptr;
  bool given(const char* option) const { return app->count(option) > 0; }
};

void add_controller_options(CLI::App& run, RunCli& c) {
  run.add_option("--scenario", c.scenario,
                 "point, window (the paper's), panda_pose_point, panda_pose_window, ur5e_position_elbow, "
                 "pa10_moving_point, pa10_crossing_sphere, panda_moving_point, panda_crossing_sphere (reproduce "
                 "--extended) or a scenario file (docs/scenarios.md)")
      ->required();
  cli::add_scheme_option(run, c.o.scheme);
  cli::add_choice(run, "--noise", c.noise, sim::kNoiseKindNames,
                  "the realisation noise of eq. (7) (default: the scenario's noise block, else zero)");
  run.add_option("--kp", c.o.kp, "feedback gain kP (default: the scenario's)")->check(cli::number_in(0));
  run.add_option("--ki", c.o.ki, "integral gain kI (default: the scenario's)")->check(cli::number_in(0));
  run.add_option("--kappa", c.o.kappa, "escape gain kappa (default: the scenario's)")->check(cli::number_in(0));
  cli::add_choice(
      run, "--avoidance", c.avoidance, kAvoidanceModeNames,
      "escape (the paper's escape velocity) or damper (the velocity-damper constraint; default: the scenario's)");
  cli::add_choice(run, "--joint-limits", c.o.joint_limits, sim::kJointLimitsNames,
                  "the joint-limit term: on, off or scenario (default scenario: off in point and window, on in files)");
  cli::add_choice(run, "--mode", c.o.mode, sim::kModeNames,
                  "continuous (the loop as an ODE; default) or discrete (the firmware loop; default on a bus)");
  run.add_option("--rate", c.o.rate_hz, "discrete mode: control rate in Hz (default 1000)")
      ->check(cli::number_in(1.0, sim::kMaxRateHz));
  cli::add_scalar_option(run, c.o.scalar);
  run.add_option("--rtol", c.o.integrator.rtol, "continuous mode: relative tolerance (default 1e-10)")
      ->check(cli::number_in(1e-14, 1e-2));
  run.add_option("--atol", c.o.integrator.atol, "continuous mode: absolute tolerance (default 1e-12)")
      ->check(cli::number_in(1e-16, 1e-2));
  run.add_option("--seed", c.seed, "random noise: the seed (default: the scenario's)")->check(cli::count());
}

void add_bus_options(CLI::App& run, RunCli& c) {
  cli::add_choice(run, "--bus", c.bus, sim::kBusNames,
                  "direct (default), loopback (the firmware loop and a drive per joint in-process) or socketcan");
  const CLI::Validator probability = cli::number_in(0.0, 1.0);
  run.add_option("--drop", c.o.faults.drop, "loopback: drop probability per cyclic frame")->check(probability);
  run.add_option("--corrupt", c.o.faults.corrupt, "loopback: corruption probability per cyclic frame")
      ->check(probability);
  run.add_option("--delay", c.o.faults.delay, "loopback: one-cycle delay probability per cyclic frame")
      ->check(probability);
  run.add_option("--duplicate", c.o.faults.duplicate, "loopback: duplication probability per cyclic frame")
      ->check(probability);
  run.add_option("--reorder", c.o.faults.reorder, "loopback: reorder probability per cyclic frame")->check(probability);
  cli::add_choice(run, "--fault-streams", c.o.faults.streams, sim::kFaultStreamsNames,
                  "loopback: the streams --drop ... --reorder act on: all (default), drives (SYNC, states, commands) "
                  "or cell (setpoints, obstacle updates)");
  run.add_option("--silence", c.silence,
                 "loopback, socketcan: JOINT@T[,...] stops drive JOINT from trajectory time T s; planner@T, "
                 "perception@T (with setpoint_rate_hz / obstacle_rate_hz) the cell's nodes");
  run.add_option("--fault-seed", c.fault_seed, "loopback: the fault schedule's seed (default 1)")->check(cli::count());
  run.add_option("--lag", c.lag_s, "loopback, socketcan: the drives' velocity time constant in s")
      ->check(cli::number_in(0));
  run.add_option("--can", c.can, "socketcan: the interface (vcan0, can0)");
  run.add_option("--realtime", c.realtime, "socketcan: SCHED_FIFO priority 1..99")->check(CLI::Range(1, 99));
}

// Where --plot keeps the figure's data while the script draws it: $TMPDIR, else /tmp.
std::string plot_scratch_parent() {
  const char* tmp = std::getenv("TMPDIR");
  return tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
}

void add_output_options(CLI::App& run, RunCli& c) {
  run.add_option("--csv", c.csv, "the time series as CSV (columns: docs/scenarios.md)")->check(cli::writable_file());
  run.add_option("--json", c.json, "the summary as JSON; - writes it to stdout (the summary line goes to stderr)")
      ->check(cli::writable_file(true));
  run.add_option("--plot", c.plot, "a figure of the run (PNG; needs python3-matplotlib)")
      ->check(cli::writable_file())
      ->check(CLI::Validator(
          [](std::string& p) -> std::string {
            const bool png = p.size() > 4 && p.compare(p.size() - 4, 4, ".png") == 0;
            if (!png) return "'" + p + "' does not end in .png (the figure is a PNG)";
            const std::string scratch = plot_scratch_parent();
            return access(scratch.c_str(), W_OK) == 0 ? ""
                                                      : "cannot write the plot's data into '" + scratch + "' (TMPDIR)";
          },
          "FILE.png"));
}

// "3@2.5,5@4,planner@1" -> joints (3, 2.5), (5, 4) and the planner from 1 s.
bool parse_silences(const std::string& text, sim::FaultSpec& faults) {
  auto& out = faults.silences;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, comma - begin);
    const std::size_t at = item.find('@');
    int joint = 0;
    double t = 0;
    if (at == std::string::npos || !CLI::detail::lexical_cast(item.substr(at + 1), t) || !std::isfinite(t) || t < 0)
      return false;
    const std::string node = item.substr(0, at);
    if (node == "planner") {
      faults.planner_silent_from_s = t;
    } else if (node == "perception") {
      faults.perception_silent_from_s = t;
    } else if (CLI::detail::lexical_cast(node, joint) && joint >= 1 && joint <= protocol::kMaxBusJoints) {
      out.emplace_back(joint, t);
    } else {
      return false;
    }
    begin = comma + 1;
  }
  return true;
}

// A gain the chosen scheme does not read (MVN reads none, Lee & Buss kappa alone; the damper mode no kappa):
// refused, not dropped. nullopt when every gain given is used.
MaybeRefusal ignored_gain(const RunCli& c) {
  const bool mvn = c.o.scheme == SchemeKind::mvn, lee_buss = c.o.scheme == SchemeKind::lee_buss;
  for (const char* option : {"--kp", "--ki"}) {
    if (c.given(option) && (mvn || lee_buss)) {
      return Refusal{option, std::string("--scheme ") + to_string(c.o.scheme) +
                                 " has no error feedback (only --scheme ntoa reads it)"};
    }
  }
  if (c.given("--kappa") && mvn)
    return Refusal{"--kappa", "--scheme mvn has no escape term (lee-buss and ntoa read it)"};
  if (c.given("--kappa") && c.given("--avoidance") && c.avoidance == AvoidanceMode::damper) {
    return Refusal{"--kappa", "--avoidance damper replaces the escape term that kappa scales"};
  }
  return std::nullopt;
}

// The options a bus goes with: --can with socketcan (either way round), --realtime with socketcan, the fault
// options with loopback; the refusal names the option the line asks for.
MaybeRefusal bus_combination(const RunCli& c) {
  const bool loopback = c.bus == sim::Bus::loopback, socketcan = c.bus == sim::Bus::socketcan;
  if (socketcan != c.given("--can")) {
    return socketcan ? Refusal::in_words("--can", "--bus socketcan needs --can IF (vcan0, can0)")
                     : Refusal::in_words("--bus", "--can needs --bus socketcan");
  }
  if (c.given("--realtime") && !socketcan) return Refusal::in_words("--bus", "--realtime needs --bus socketcan");
  for (const char* option :
       {"--drop", "--corrupt", "--delay", "--duplicate", "--reorder", "--fault-seed", "--fault-streams"}) {
    if (c.given(option) && !loopback) return Refusal::in_words("--bus", std::string(option) + " needs --bus loopback");
  }
  return std::nullopt;
}

// The combinations the options alone cannot check; nullopt when the run may start.
MaybeRefusal check_combinations(RunCli& c) {
  const bool loopback = c.bus == sim::Bus::loopback, socketcan = c.bus == sim::Bus::socketcan;
  if ((loopback || socketcan) && !c.given("--mode")) c.o.mode = Mode::discrete;  // a bus carries the discrete loop
  if ((loopback || socketcan) && c.o.mode != Mode::discrete)
    return Refusal::in_words("--mode", "--bus " + std::string(sim::to_string(c.bus)) + " needs --mode discrete");
  if (MaybeRefusal bus = bus_combination(c)) return bus;
  const auto& f = c.o.faults;
  if (f.drop + f.corrupt + f.delay + f.duplicate + f.reorder > 1)
    return Refusal::in_words("--drop ... --reorder", "the fault probabilities add up to more than 1");
  for (const char* option : {"--silence", "--lag"}) {
    if (c.given(option) && !loopback && !socketcan)
      return Refusal::in_words("--bus", std::string(option) + " needs --bus loopback or socketcan");
  }
  if (c.given("--silence") && !parse_silences(c.silence, c.o.faults)) {
    return Refusal{"--silence", "expects JOINT@T, planner@T or perception@T with JOINT 1.." +
                                    std::to_string(protocol::kMaxBusJoints) +
                                    " (and at most the arm's joints) and T >= 0 s, got '" + c.silence + "'"};
  }
  if (MaybeRefusal ignored = ignored_gain(c)) return ignored;
  if (c.o.mode != Mode::discrete && c.o.scalar != ScalarKind::double_)
    return Refusal::in_words("--mode", "--scalar float|fixed needs --mode discrete");
  if (c.o.mode == Mode::continuous && c.given("--rate"))
    return Refusal::in_words("--mode", "--rate applies to --mode discrete only");
  return std::nullopt;
}

void apply_options(RunCli& c, sim::Scenario& scenario) {
  c.o.bus = c.bus;
  c.o.can_interface = c.can;
  if (c.given("--noise")) c.o.noise = c.noise;
  if (c.given("--avoidance")) c.o.avoidance = c.avoidance;
  if (c.given("--seed")) scenario.random_noise.seed = c.seed;
  if (c.given("--fault-seed")) c.o.faults.seed = c.fault_seed;
  if (c.given("--lag")) c.o.drive.velocity_lag_s = c.lag_s;
  const double steps = scenario.path.duration_s * (c.o.mode == Mode::discrete ? c.o.rate_hz : 1000.0);
  c.o.progress = scenario.path.duration_s >= 60.0 || steps >= 1e6;
  if (c.realtime > 0) {
    std::string note;
    hal::request_realtime(c.realtime, note);
    std::fprintf(stderr, "ntoa-sim: %s\n", note.c_str());
  }
}

void print_bus_summary(std::FILE* out, const sim::BusReport& b) {
  if (!b.used) return;
  std::fprintf(
      out, "  bus: %ld frames, %ld commands, %ld unsafe; faults injected %ld, detected %ld; final state %s (fault %s)",
      b.frames_sent, b.commands, b.unsafe_commands, b.injected_total, b.detected_total, b.final_state.c_str(),
      b.fault_reason.c_str());
  if (b.safe_stop_at_s >= 0) std::fprintf(out, ", left OPERATIONAL at t = %.3f s", b.safe_stop_at_s);
  std::fprintf(out, "\n");
  if (b.kind == "socketcan") {
    const auto period = sim::percentiles(b.sync_period_us);
    const auto latency = sim::percentiles(b.response_latency_us);
    std::fprintf(out,
                 "  timing: SYNC period p50 %.0f / p99 %.0f / max %.0f us (nominal %.0f); SYNC->command p50 %.0f / p99 "
                 "%.0f / max %.0f us; "
                 "%ld command(s) missed their period\n",
                 period[0], period[1], period[2], b.period_us, latency[0], latency[1], latency[2], b.late_commands);
  }
}

void print_summary(std::FILE* out, const sim::RunResult& r, const sim::Scenario& scenario) {
  char distance[48] = "none (no obstacle)";
  if (!scenario.obstacles.empty())
    std::snprintf(distance, sizeof distance, "%.4f m at link %d", r.min_distance_m, r.nearest_link);
  std::fprintf(out,
               "%s %s avoidance=%s noise=%s %s %s: MAV e = [%.3e %.3e %.3e] m over [0, %.3f] s, final |e| = %.3e m, "
               "min d_m = %s, "
               "%zu interval(s) below %.3f m; outcome %s%s%s\n",
               r.scenario.c_str(), r.scheme.c_str(), r.avoidance.c_str(), r.noise.c_str(), r.mode.c_str(),
               r.scalar.c_str(), r.mav_error_m(0), r.mav_error_m(1), r.mav_error_m(2), r.tracking_until_s,
               r.final_error_norm_m, distance, r.collision_intervals_s.size(), scenario.safety_distance_m,
               sim::to_string(r.outcome), r.outcome == sim::Outcome::ok ? "" : ": ", r.reason.c_str());
  if (!scenario.obstacles.empty()) {
    const bool damper = r.avoidance == "damper";
    std::fprintf(out, "  avoidance %s: %s in %ld of %ld steps\n", r.avoidance.c_str(),
                 damper ? "damper rows active" : "escape acted",
                 damper ? r.clearance_active_steps : r.escape_active_steps, r.observations);
  }
  if (r.task == "pose") {
    const Vector3<double>& eo = r.mav_orientation_error_rad;
    std::fprintf(out, "  %s pose task: MAV e_o = [%.3e %.3e %.3e] rad\n", r.robot.c_str(), eo(0), eo(1), eo(2));
  }
  if (r.gains_mapped) {
    std::fprintf(out, "  discrete gains pole-matched: kP %.4g -> %.4g, kI %.4g -> %.4g\n", r.kp, r.applied_kp, r.ki,
                 r.applied_ki);
  }
  print_bus_summary(out, r.bus);
}

// The figure only: its CSV and metadata go to a temporary folder that is removed afterwards.
bool write_plot(const sim::RunResult& r, const sim::Scenario& scenario, nlohmann::json meta, const std::string& png,
                std::string& error) {
  const std::string parent = plot_scratch_parent();
  std::string pattern = parent + "/ntoa-plot-XXXXXX";
  char* folder = mkdtemp(pattern.data());
  if (folder == nullptr) {
    error = "cannot make a temporary folder in '" + parent + "' for the plot's data (TMPDIR)";
    return false;
  }
  const std::string csv = std::string(folder) + "/run.csv", meta_path = std::string(folder) + "/meta.json";
  meta["obstacles"] = sim::obstacles_json(scenario);
  meta["safety_distance_m"] = scenario.safety_distance_m;
  bool ok = sim::write_csv(r, csv, error) && static_cast<bool>(std::ofstream(meta_path) << meta.dump() << "\n");
  ok = ok && sim::run_plot_script("plot_run.py", {"--csv", csv, "--meta", meta_path, "--out", png}, error);
  std::remove(csv.c_str());
  std::remove(meta_path.c_str());
  rmdir(folder);
  return ok;
}

int write_outputs(const RunCli& c, const sim::RunResult& r, const sim::Scenario& scenario) {
  std::string error;
  const nlohmann::json j = sim::to_json(r);
  if (c.json == "-") {
    std::cout << j.dump(2) << "\n";
  } else if (!c.json.empty() && !(std::ofstream(c.json) << j.dump(2) << "\n")) {
    return cli::usage_error("ntoa-sim", "--json: cannot write '" + c.json + "'");
  }
  if (!c.csv.empty() && !sim::write_csv(r, c.csv, error)) return cli::usage_error("ntoa-sim", "--csv: " + error);
  if (!c.plot.empty() && !write_plot(r, scenario, j, c.plot, error))
    return cli::usage_error("ntoa-sim", "--plot: " + error);
  return cli::kExitOk;
}

int run_command(RunCli& c) {
  sim::Scenario scenario;
  std::string error;
  if (!sim::resolve_scenario(c.scenario, scenario, error)) return cli::usage_error("ntoa-sim", error);
  if (const MaybeRefusal problem = check_combinations(c)) return cli::usage_error("ntoa-sim", problem->message());
  if (const MaybeRefusal limit = sim::check_run_limits(scenario, c.o))
    return cli::usage_error("ntoa-sim", limit->message());
  const sim::NoiseKind noise = c.given("--noise") ? c.noise : scenario.default_noise;
  if (c.given("--seed") && noise != sim::NoiseKind::random) {
    return cli::usage_error(
        "ntoa-sim", "--seed applies to the random noise only (--noise random, or a scenario whose noise is random)");
  }
  apply_options(c, scenario);
  const sim::RunResult r = sim::run_simulation(scenario, c.o);
  if (!r.bus.open_error.empty()) return cli::usage_error("ntoa-sim", r.bus.open_error);
  if (r.input_rejected()) return cli::usage_error("ntoa-sim", r.reason);
  print_summary(c.json == "-" ? stderr : stdout, r, scenario);
  if (const int status = write_outputs(c, r, scenario); status != cli::kExitOk) return status;
  return r.outcome == sim::Outcome::ok ? cli::kExitOk : cli::kExitOutcome;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("ntoa-sim: the NTOA controller against a simulated arm (docs/scenarios.md, docs/reproduction.md)",
               "ntoa-sim");
  cli::strict_options(app);
  app.require_subcommand(1, 1);
  app.footer(
      "Exit status: 0 ok, 1 the run's outcome is not ok (safety_violation, contact, safe_stop, diverged, "
      "joint_limits), 2 bad input.");
  RunCli run_cli;
  CLI::App* run = app.add_subcommand("run", "one run: a scene, a scheme, a noise, directly or over a CAN bus");
  run_cli.app = run;
  add_controller_options(*run, run_cli);
  add_bus_options(*run, run_cli);
  add_output_options(*run, run_cli);
  std::string out_dir = "out/reproduce";
  CLI::App* reproduce =
      app.add_subcommand("reproduce", "every experiment of the paper's section 4, its checks, tables and figures");
  reproduce->add_option("--out", out_dir, "the output folder (default out/reproduce)");
  bool extended = false;
  reproduce->add_flag(
      "--extended", extended,
      "also the experiments beyond the paper: Panda pose task with a point and a window, UR5e with an obstacle "
      "at the elbow, MVN against NTOA at zero, constant and time-varying noise (their own checks)");
  if (const int status = cli::parse(app, argc, argv); status >= 0) return status;
  if (*run) return run_command(run_cli);
  return ntoa::sim::reproduce(out_dir, extended);
}
