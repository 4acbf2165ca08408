// ntoa-sim: the host simulator's command line.
//   ntoa-sim run --scenario point|window|FILE --scheme mvn|lee-buss|ntoa --noise zero|constant|time-varying|random
//                [--kp K --ki K --kappa K] [--mode continuous|discrete] [--rate HZ] [--rtol R --atol A] [--seed N]
//                [--csv FILE] [--json FILE|-] [--plot FILE.png]
//                [--bus direct|loopback] [--drop P] [--corrupt P] [--delay P] [--duplicate P] [--reorder P]
//                [--silence JOINT@T[,JOINT@T...]] [--fault-seed N] [--lag TAU]
//   ntoa-sim reproduce [--out DIR]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ntoa/hal/posix_clock.hpp"
#include "ntoa/sim/report.hpp"
#include "reproduce.hpp"

namespace {

using ntoa::sim::Mode;
using ntoa::sim::NoiseKind;

int usage_error(const std::string& message) {
  std::fprintf(stderr, "ntoa-sim: %s (try ntoa-sim --help)\n", message.c_str());
  return 2;
}

void print_help() {
  std::printf(
      "usage:\n"
      "  ntoa-sim run --scenario point|window|FILE [--scheme mvn|lee-buss|ntoa] [--noise zero|constant|time-varying|random]\n"
      "               [--kp K] [--ki K] [--kappa K] [--mode continuous|discrete] [--rate HZ]\n"
      "               [--scalar double|float|fixed] [--rtol R] [--atol A] [--seed N]\n"
      "               [--csv FILE] [--json FILE|-] [--plot FILE.png]\n"
      "               [--bus direct|loopback] [--drop P] [--corrupt P] [--delay P] [--duplicate P] [--reorder P]\n"
      "               [--silence JOINT@T[,JOINT@T...]] [--fault-seed N] [--lag TAU]\n"
      "               [--bus socketcan --can IF [--realtime PRIO]]   drives and plant only, against an ntoa-controller on IF\n"
      "  ntoa-sim reproduce [--out DIR]     every experiment of the paper's section 4 (default out/reproduce)\n"
      "defaults: --scheme ntoa --noise zero --mode continuous --rate 1000 --rtol 1e-10 --atol 1e-12;\n"
      "gains default to the scenario's (kP = kI = 10, kappa = 1 for the built-in scenes); --seed sets the\n"
      "random noise's seed. --bus loopback runs the firmware control loop and seven drive emulators over the\n"
      "in-process CAN bus (discrete mode); the fault options (probability per cyclic frame; --silence stops a\n"
      "drive from trajectory time T on; --lag is the drives' velocity time constant in s) need it. Exit status: 0 ok, 1 the run failed (reason in the summary and JSON), 2 bad input.\n");
}

bool parse_double(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(out);
}

// Parses "--key value" pairs; every option takes a value.
bool parse_options(int argc, char** argv, int first, const std::vector<std::string>& allowed,
                   std::map<std::string, std::string>& out, std::string& error) {
  for (int i = first; i < argc; ++i) {
    const std::string key = argv[i];
    bool known = false;
    for (const auto& a : allowed) known = known || key == a;
    if (!known) {
      error = "unknown option '" + key + "'";
      return false;
    }
    if (i + 1 >= argc) {
      error = "option " + key + " needs a value";
      return false;
    }
    out[key] = argv[++i];
  }
  return true;
}

bool parse_count(const std::string& text, unsigned long long& out) {
  char* end = nullptr;
  out = std::strtoull(text.c_str(), &end, 10);
  return !text.empty() && *end == '\0' && text[0] != '-';
}

// "3@2.5,5@4" -> (3, 2.5), (5, 4).
bool parse_silences(const std::string& text, std::vector<std::pair<int, double>>& out) {
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, comma - begin);
    const std::size_t at = item.find('@');
    double t = 0;
    unsigned long long joint = 0;
    if (at == std::string::npos || !parse_count(item.substr(0, at), joint) || joint < 1 || joint > 7 ||
        !parse_double(item.substr(at + 1), t) || t < 0) {
      return false;
    }
    out.emplace_back(static_cast<int>(joint), t);
    begin = comma + 1;
  }
  return !out.empty();
}

// --bus and the fault options; returns 0 or the usage-error exit status.
int parse_bus_options(std::map<std::string, std::string>& opt, ntoa::sim::RunOptions& o) {
  if (opt.count("--bus")) {
    if (opt["--bus"] == "loopback") o.bus = ntoa::sim::Bus::loopback;
    else if (opt["--bus"] == "socketcan") o.bus = ntoa::sim::Bus::socketcan;
    else if (opt["--bus"] != "direct") return usage_error("unknown bus '" + opt["--bus"] + "' (direct, loopback, socketcan)");
  }
  const bool loopback = o.bus == ntoa::sim::Bus::loopback;
  const bool socketcan = o.bus == ntoa::sim::Bus::socketcan;
  if ((loopback || socketcan) && !opt.count("--mode")) o.mode = Mode::discrete;  // a bus carries the discrete loop
  if ((loopback || socketcan) && o.mode != Mode::discrete) return usage_error("--bus " + opt["--bus"] + " needs --mode discrete");
  if (socketcan != (opt.count("--can") > 0)) return usage_error(socketcan ? "--bus socketcan needs --can IF (vcan0, can0)" : "--can needs --bus socketcan");
  if (socketcan) o.can_interface = opt["--can"];
  if (opt.count("--realtime")) {
    unsigned long long prio = 0;
    if (!socketcan) return usage_error("--realtime needs --bus socketcan");
    if (!parse_count(opt["--realtime"], prio) || prio < 1 || prio > 99) return usage_error("--realtime expects a priority 1..99");
    std::string note;
    ntoa::hal::request_realtime(static_cast<int>(prio), note);
    std::fprintf(stderr, "ntoa-sim: %s\n", note.c_str());
  }
  const struct {
    const char* key;
    double* target;
  } probabilities[] = {{"--drop", &o.faults.drop}, {"--corrupt", &o.faults.corrupt}, {"--delay", &o.faults.delay},
                       {"--duplicate", &o.faults.duplicate}, {"--reorder", &o.faults.reorder}};
  for (const auto& p : probabilities) {
    if (!opt.count(p.key)) continue;
    if (!loopback) return usage_error(std::string(p.key) + " needs --bus loopback");
    if (!parse_double(opt[p.key], *p.target) || *p.target < 0 || *p.target > 1) {
      return usage_error(std::string(p.key) + " expects a probability in [0, 1], got '" + opt[p.key] + "'");
    }
  }
  if (o.faults.drop + o.faults.corrupt + o.faults.delay + o.faults.duplicate + o.faults.reorder > 1) {
    return usage_error("the fault probabilities add up to more than 1");
  }
  if (opt.count("--silence")) {
    if (!loopback && !socketcan) return usage_error("--silence needs --bus loopback or socketcan");
    if (!parse_silences(opt["--silence"], o.faults.silences)) {
      return usage_error("--silence expects JOINT@T with JOINT 1..7 and T >= 0 s, got '" + opt["--silence"] + "'");
    }
  }
  if (opt.count("--fault-seed")) {
    if (!loopback) return usage_error("--fault-seed needs --bus loopback");
    unsigned long long seed = 0;
    if (!parse_count(opt["--fault-seed"], seed)) return usage_error("--fault-seed expects a non-negative integer, got '" + opt["--fault-seed"] + "'");
    o.faults.seed = seed;
  }
  if (opt.count("--lag")) {
    if (!loopback && !socketcan) return usage_error("--lag needs --bus loopback or socketcan");
    if (!parse_double(opt["--lag"], o.drive.velocity_lag_s) || o.drive.velocity_lag_s < 0) {
      return usage_error("--lag expects a time constant >= 0 s, got '" + opt["--lag"] + "'");
    }
  }
  return 0;
}

void print_bus_summary(const ntoa::sim::BusReport& b) {
  if (!b.used) return;
  std::printf("  bus: %ld frames, %ld commands, %ld unsafe; faults injected %ld, detected %ld; final state %s (fault %s)",
              b.frames_sent, b.commands, b.unsafe_commands, b.injected_total, b.detected_total, b.final_state.c_str(), b.fault_reason.c_str());
  if (b.safe_stop_at_s >= 0) std::printf(", left OPERATIONAL at t = %.3f s", b.safe_stop_at_s);
  std::printf("\n");
  if (b.kind == "socketcan") {
    const auto period = ntoa::sim::percentiles(b.sync_period_us);
    const auto latency = ntoa::sim::percentiles(b.response_latency_us);
    std::printf("  timing: SYNC period p50 %.0f / p99 %.0f / max %.0f us (nominal %.0f); SYNC->command p50 %.0f / p99 %.0f / max %.0f us; "
                "%ld command(s) missed their period\n",
                period[0], period[1], period[2], b.period_us, latency[0], latency[1], latency[2], b.late_commands);
  }
}

int run_command(int argc, char** argv) {
  std::map<std::string, std::string> opt;
  std::string error;
  if (!parse_options(argc, argv, 2,
                     {"--scenario", "--scheme", "--noise", "--kp", "--ki", "--kappa", "--mode", "--rate", "--rtol",
                      "--atol", "--seed", "--scalar", "--csv", "--json", "--plot", "--bus", "--drop", "--corrupt", "--delay",
                      "--duplicate", "--reorder", "--silence", "--fault-seed", "--lag", "--can", "--realtime"},
                     opt, error)) {
    return usage_error(error);
  }
  if (!opt.count("--scenario")) return usage_error("run needs --scenario point|window|FILE");
  ntoa::sim::Scenario scenario;
  if (!ntoa::sim::resolve_scenario(opt["--scenario"], scenario, error)) return usage_error(error);

  ntoa::sim::RunOptions o;
  const std::string scheme = opt.count("--scheme") ? opt["--scheme"] : "ntoa";
  if (scheme == "mvn") o.scheme = ntoa::SchemeKind::mvn;
  else if (scheme == "lee-buss") o.scheme = ntoa::SchemeKind::lee_buss;
  else if (scheme == "ntoa") o.scheme = ntoa::SchemeKind::ntoa;
  else return usage_error("unknown scheme '" + scheme + "' (mvn, lee-buss, ntoa)");
  if (opt.count("--noise") && !ntoa::sim::parse_noise_kind(opt["--noise"], o.noise)) {
    return usage_error("unknown noise '" + opt["--noise"] + "' (zero, constant, time-varying, random)");
  }
  if (opt.count("--mode")) {
    if (opt["--mode"] == "continuous") o.mode = Mode::continuous;
    else if (opt["--mode"] == "discrete") o.mode = Mode::discrete;
    else return usage_error("unknown mode '" + opt["--mode"] + "' (continuous, discrete)");
  }
  const struct {
    const char* key;
    double* target;
    bool positive;
  } numbers[] = {{"--kp", &o.kp, false}, {"--ki", &o.ki, false}, {"--kappa", &o.kappa, false},
                 {"--rate", &o.rate_hz, true}, {"--rtol", &o.integrator.rtol, true}, {"--atol", &o.integrator.atol, true}};
  for (const auto& n : numbers) {
    if (!opt.count(n.key)) continue;
    double v = 0;
    if (!parse_double(opt[n.key], v)) return usage_error(std::string(n.key) + " expects a number, got '" + opt[n.key] + "'");
    if (n.positive ? !(v > 0) : v < 0) return usage_error(std::string(n.key) + (n.positive ? " must be > 0" : " must be >= 0"));
    *n.target = v;
  }
  if (opt.count("--seed")) {
    unsigned long long seed = 0;
    if (!parse_count(opt["--seed"], seed)) {
      return usage_error("--seed expects a non-negative integer, got '" + opt["--seed"] + "'");
    }
    scenario.random_noise.seed = seed;
  }
  if (const int status = parse_bus_options(opt, o); status != 0) return status;
  if (opt.count("--scalar")) {
    if (!ntoa::sim::parse_scalar_kind(opt["--scalar"], o.scalar)) {
      return usage_error("unknown scalar '" + opt["--scalar"] + "' (double, float, fixed)");
    }
    if (o.mode != Mode::discrete && o.scalar != ntoa::sim::ScalarKind::double_) {
      return usage_error("--scalar float|fixed needs --mode discrete");
    }
  }
  if (o.mode == Mode::continuous && opt.count("--rate")) return usage_error("--rate applies to --mode discrete only");

  const ntoa::sim::RunResult r = ntoa::sim::run_simulation(scenario, o);
  if (!r.bus.open_error.empty()) return usage_error(r.bus.open_error);
  std::printf("%s %s noise=%s %s %s: MAV e = [%.3e %.3e %.3e] m, final |e| = %.3e m, min d_m = %.4f m, %zu interval(s) "
              "below %.3f m%s%s\n",
              r.scenario.c_str(), r.scheme.c_str(), r.noise.c_str(), r.mode.c_str(), r.scalar.c_str(), r.mav_error_m(0), r.mav_error_m(1),
              r.mav_error_m(2), r.final_error_norm_m, r.min_distance_m, r.collision_intervals_s.size(),
              scenario.safety_distance_m, r.failed ? ", FAILED: " : "", r.reason.c_str());
  if (r.gains_mapped) {
    std::printf("  discrete gains pole-matched: kP %.4g -> %.4g, kI %.4g -> %.4g\n", r.kp, r.applied_kp, r.ki, r.applied_ki);
  }
  print_bus_summary(r.bus);
  nlohmann::json j = ntoa::sim::to_json(r);
  if (opt.count("--json")) {
    if (opt["--json"] == "-") {
      std::cout << j.dump(2) << "\n";
    } else {
      std::ofstream out(opt["--json"]);
      if (!(out << j.dump(2) << "\n")) return usage_error("cannot write JSON file '" + opt["--json"] + "'");
    }
  }
  std::string csv = opt.count("--csv") ? opt["--csv"] : "";
  if (opt.count("--plot") && csv.empty()) csv = opt["--plot"] + ".csv";
  if (!csv.empty() && !ntoa::sim::write_csv(r, csv, error)) return usage_error(error);
  if (opt.count("--plot")) {
    const std::string meta = opt["--plot"] + ".json";
    j["obstacles"] = ntoa::sim::obstacles_json(scenario);
    j["safety_distance_m"] = scenario.safety_distance_m;
    std::ofstream(meta) << j.dump() << "\n";
    if (!ntoa::sim::run_plot_script("plot_run.py", "--csv '" + csv + "' --meta '" + meta + "' --out '" + opt["--plot"] + "'", error)) {
      return usage_error(error);
    }
  }
  return r.failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage_error("missing command: run or reproduce");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    print_help();
    return 0;
  }
  if (command == "run") return run_command(argc, argv);
  if (command == "reproduce") {
    std::map<std::string, std::string> opt;
    std::string error;
    if (!parse_options(argc, argv, 2, {"--out"}, opt, error)) return usage_error(error);
    return ntoa::sim::reproduce(opt.count("--out") ? opt["--out"] : "out/reproduce");
  }
  return usage_error("unknown command '" + command + "'");
}
