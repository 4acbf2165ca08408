// SPDX-License-Identifier: Apache-2.0
#include "experiments/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "experiments/clearance_study.hpp"
#include "ntoa/sim/cell_study.hpp"
#include "ntoa/sim/report.hpp"

namespace ntoa::sim {
namespace {

struct Experiment {
  std::string id;
  std::string scene;
  SchemeKind scheme;
  NoiseKind noise;
  Mode mode;
  double gain;                                      // kP = kI = gain (NTOA only)
  std::string figure;                               // caption when a figure is drawn, empty otherwise
  bool extended = false;                            // beyond the paper (--extended): other arms and the pose task
  AvoidanceMode avoidance = AvoidanceMode::escape;  // the damper mode in the extended runs only
};

// A built-in scene of the paper or an extended one; the paper's noise presets in both.
Scenario scene_of(const std::string& name) {
  Scenario sc;
  if (builtin_scenario(name, sc) || extended_scenario(name, sc)) return sc;
  throw std::logic_error("no scene " + name);
}

// The paper's Table 1 (zero noise) and Table 2 (constant noise), MAV of e_X, e_Y, e_Z in m.
struct PaperRow {
  double gain;
  double mav[3];
};
const PaperRow kTable1[] = {{10, {4.874e-6, 3.449e-6, 2.741e-6}},
                            {100, {4.138e-7, 1.052e-6, 9.202e-7}},
                            {1000, {2.392e-7, 3.708e-7, 4.321e-7}}};
const PaperRow kTable2[] = {{1e3, {9.457e-5, 1.419e-4, 1.893e-4}},
                            {1e4, {9.466e-6, 1.421e-5, 1.893e-5}},
                            {1e5, {9.441e-7, 1.425e-6, 1.907e-6}}};

std::string gain_tag(double g) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%g", g);
  return buf;
}

// Each extended scene, MVN and NTOA, at zero, constant and time-varying noise, as the firmware runs (1 kHz).
void add_extended(std::vector<Experiment>& list) {
  for (const char* scene_name : kExtendedScenarioNames) {
    const std::string scene = scene_name;
    for (NoiseKind n : {NoiseKind::zero, NoiseKind::constant, NoiseKind::time_varying}) {
      for (SchemeKind s : {SchemeKind::mvn, SchemeKind::ntoa}) {
        const double gain = n == NoiseKind::zero ? 10 : 1e3;
        std::string id = scene + "_" + to_string(s) + "_" + to_string(n) + "_discrete";
        if (s == SchemeKind::ntoa) id += "_k" + gain_tag(gain);
        const std::string figure = scene + ": " + to_string(s) + ", " + to_string(n) + " noise, 1 kHz" +
                                   (s == SchemeKind::ntoa ? ", kP = kI = " + gain_tag(gain) : "");
        list.push_back({id, scene, s, n, Mode::discrete, gain, figure, true});
      }
    }
  }
  // The paper's two scenes in the damper mode, NTOA at the same gains.
  for (const char* scene : {"point", "window"}) {
    for (NoiseKind n : {NoiseKind::zero, NoiseKind::constant, NoiseKind::time_varying}) {
      const double gain = n == NoiseKind::zero ? 10 : 1e3;
      const std::string id = std::string(scene) + "_ntoa_damper_" + to_string(n) + "_discrete_k" + gain_tag(gain);
      const std::string figure =
          n == NoiseKind::zero ? std::string(scene) + ": NTOA in the damper mode, zero noise, 1 kHz, kP = kI = 10" : "";
      list.push_back({id, scene, SchemeKind::ntoa, n, Mode::discrete, gain, figure, true, AvoidanceMode::damper});
    }
  }
}

std::vector<Experiment> experiments(bool extended) {
  std::vector<Experiment> list;
  const auto add = [&](const std::string& scene, SchemeKind s, NoiseKind n, Mode m, double gain,
                       const std::string& fig = "") {
    std::string id = scene + "_" + to_string(s) + "_" + to_string(n) + "_" + to_string(m);
    if (s == SchemeKind::ntoa) id += "_k" + gain_tag(gain);
    list.push_back({id, scene, s, n, m, gain, fig});
  };
  const Mode C = Mode::continuous, D = Mode::discrete;
  add("point", SchemeKind::mvn, NoiseKind::zero, C, 0, "Fig. 1: MVN, point obstacle, zero noise");
  add("point", SchemeKind::lee_buss, NoiseKind::zero, C, 0, "Fig. 2: Lee & Buss, point obstacle, zero noise");
  add("point", SchemeKind::mvn, NoiseKind::zero, D, 0);
  add("point", SchemeKind::lee_buss, NoiseKind::zero, D, 0, "Fig. 2 (1 kHz discrete): Lee & Buss drift");
  for (const PaperRow& row : kTable1) {
    add("point", SchemeKind::ntoa, NoiseKind::zero, C, row.gain,
        row.gain == 10 ? "Fig. 3: NTOA kP = kI = 10, point, zero noise" : "");
    add("point", SchemeKind::ntoa, NoiseKind::zero, D, row.gain,
        row.gain == 10 ? "Fig. 3 (1 kHz discrete): NTOA kP = kI = 10" : "");
  }
  for (const PaperRow& row : kTable2) {
    add("point", SchemeKind::ntoa, NoiseKind::constant, C, row.gain,
        row.gain == 1e3 ? "Fig. 4: NTOA kP = kI = 1e3, point, constant noise" : "");
  }
  add("point", SchemeKind::ntoa, NoiseKind::constant, D, 1e3);
  add("point", SchemeKind::lee_buss, NoiseKind::constant, C, 0,
      "Lee & Buss under constant noise (the paper: the simulation failed)");
  add("point", SchemeKind::ntoa, NoiseKind::time_varying, C, 1e3,
      "Fig. 5: NTOA kP = kI = 1e3, point, time-varying noise");
  add("point", SchemeKind::ntoa, NoiseKind::random, C, 1e3);
  add("window", SchemeKind::mvn, NoiseKind::zero, C, 0, "Fig. 6: MVN, window obstacle, zero noise");
  add("window", SchemeKind::lee_buss, NoiseKind::zero, C, 0);
  add("window", SchemeKind::ntoa, NoiseKind::zero, C, 10, "Fig. 7-8: NTOA kP = kI = 10, window, zero noise");
  add("window", SchemeKind::ntoa, NoiseKind::constant, C, 1e3, "Fig. 7-8: NTOA kP = kI = 1e3, window, constant noise");
  add("window", SchemeKind::ntoa, NoiseKind::time_varying, C, 1e3,
      "Fig. 7-8: NTOA kP = kI = 1e3, window, time-varying noise");
  add("window", SchemeKind::ntoa, NoiseKind::random, C, 1e3);
  if (extended) add_extended(list);
  return list;
}

struct Check {
  std::string what;
  bool passed;
};

const RunResult* find(const std::vector<RunResult>& runs, const std::vector<Experiment>& ex, const std::string& id) {
  for (std::size_t i = 0; i < ex.size(); ++i) {
    if (ex[i].id == id) return &runs[i];
  }
  return nullptr;
}

// printf-style formatting of one number into a string (format checked by the compiler at each call).
__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...) {
  char buf[64];
  va_list args;
  va_start(args, f);
  std::vsnprintf(buf, sizeof buf, f, args);
  va_end(args);
  return buf;
}

std::string mav_cells(const Vector3<double>& v) {
  return fmt("%.3e", v(0)) + " | " + fmt("%.3e", v(1)) + " | " + fmt("%.3e", v(2));
}

// Fixed-point rounding as the paper's "noise from truncation, rounding": ten circles in 100 s on the
// point scene, each scheme run by the Q31.32 controller and by the double one; the deviation
// |e_fixed(t) - e_double(t)| is what rounding alone did.
struct RoundingRow {
  std::string scheme;
  double first_circle_m = 0, last_circle_m = 0, overall_m = 0, end_s = 0;
  std::string note;
};

std::vector<RoundingRow> rounding_experiment(const std::string& csv_path) {
  Scenario sc;
  builtin_scenario("point", sc);
  sc.path.duration_s = 100.0;
  sc.path.turns = 10.0;
  std::vector<RoundingRow> rows;
  std::vector<std::vector<double>> deviation;
  std::vector<double> times;
  for (SchemeKind scheme : {SchemeKind::mvn, SchemeKind::lee_buss, SchemeKind::ntoa}) {
    RunOptions o;
    o.scheme = scheme;
    o.mode = Mode::discrete;
    o.record_interval_s = 0.01;
    const RunResult d = run_simulation(sc, o);
    o.scalar = ScalarKind::fixed;
    const RunResult q = run_simulation(sc, o);
    RoundingRow row;
    row.scheme = ntoa::to_string(scheme);
    const std::size_t n = std::min(d.samples.size(), q.samples.size());
    std::vector<double> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = (d.samples[i].error_m - q.samples[i].error_m).norm();
    row.end_s = n ? d.samples[n - 1].t_s : 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = d.samples[i].t_s;
      if (t < 10.0) row.first_circle_m = std::max(row.first_circle_m, dev[i]);
      if (t >= row.end_s - 10.0) row.last_circle_m = std::max(row.last_circle_m, dev[i]);
      row.overall_m = std::max(row.overall_m, dev[i]);
    }
    if (d.failed) row.note = d.reason;
    rows.push_back(row);
    deviation.push_back(dev);
    if (times.size() < n) {
      times.clear();
      for (std::size_t i = 0; i < n; ++i) times.push_back(d.samples[i].t_s);
    }
  }
  std::FILE* f = std::fopen(csv_path.c_str(), "w");
  if (f != nullptr) {
    std::fprintf(f, "t_s,mvn_m,lee_buss_m,ntoa_m\n");
    for (std::size_t i = 0; i < times.size(); ++i) {
      std::fprintf(f, "%.3f", times[i]);
      for (const auto& dev : deviation) {
        if (i < dev.size())
          std::fprintf(f, ",%.6e", dev[i]);
        else
          std::fprintf(f, ",");
      }
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  return rows;
}

namespace fs = std::filesystem;

// Everything a reproduction accumulates: the runs, their JSON, the Markdown tables and the checks.
struct Reproduction {
  explicit Reproduction(bool extended) : ex(experiments(extended)) {}
  std::vector<Experiment> ex;
  std::vector<RunResult> runs;
  nlohmann::json json = {{"runs", nlohmann::json::array()}};
  std::ostringstream md;
  std::vector<Check> checks;
  std::vector<Check> extended_checks;  // not the paper's: its checks stay as they are
  const RunResult* run(const std::string& id) const { return find(runs, ex, id); }
};

bool plot_run_figure(const std::string& out_dir, const Experiment& e, const Scenario& sc, const RunResult& r,
                     nlohmann::json meta) {
  std::string error;
  const std::string base = (fs::path(out_dir) / "runs" / e.id).string();
  meta["obstacles"] = obstacles_json(sc);
  meta["safety_distance_m"] = sc.safety_distance_m;
  meta["title"] = e.figure;
  std::ofstream(base + ".json") << meta.dump() << "\n";
  if (!write_csv(r, base + ".csv", error) ||
      !run_plot_script("plot_run.py",
                       {"--csv", base + ".csv", "--meta", base + ".json", "--out",
                        (fs::path(out_dir) / "figures" / (e.id + ".png")).string()},
                       error)) {
    std::fprintf(stderr, "ntoa-sim: %s\n", error.c_str());
    return false;
  }
  return true;
}

bool run_experiments(const std::string& out_dir, Reproduction& rep) {
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    const Experiment& e = rep.ex[i];
    const Scenario sc = scene_of(e.scene);
    RunOptions o;
    o.scheme = e.scheme;
    o.noise = e.noise;
    o.mode = e.mode;
    if (e.scheme == SchemeKind::ntoa) o.kp = o.ki = e.gain;
    if (e.avoidance != AvoidanceMode::escape) o.avoidance = e.avoidance;
    std::printf("[%2zu/%zu] %-48s ", i + 1, rep.ex.size(), e.id.c_str());
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    rep.runs.push_back(run_simulation(sc, o));
    const RunResult& r = rep.runs.back();
    std::printf("%6.1f s  MAV |e| %.2e m  d_m %.4f m  %s%s%s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), r.mav_error_m.maxCoeff(),
                r.min_distance_m, to_string(r.outcome), r.outcome == Outcome::ok ? "" : ": ", r.reason.c_str());
    nlohmann::json j = to_json(r);
    j["id"] = e.id;
    rep.json[e.extended ? "extended_runs" : "runs"].push_back(j);
    if (!e.figure.empty() && !plot_run_figure(out_dir, e, sc, r, j)) return false;
  }
  return true;
}

void table1(Reproduction& rep) {
  nlohmann::json table = nlohmann::json::array();
  rep.md << "## Table 1: NTOA, point obstacle, zero noise\n\n"
         << "| kP = kI | mode | MAV e_X | MAV e_Y | MAV e_Z | paper e_X | paper e_Y | paper e_Z "
            "|\n|---|---|---|---|---|---|---|---|\n";
  for (const PaperRow& row : kTable1) {
    for (const char* mode : {"continuous", "discrete"}) {
      const RunResult* r = rep.run("point_ntoa_zero_" + std::string(mode) + "_k" + gain_tag(row.gain));
      rep.md << "| " << gain_tag(row.gain) << " | " << mode << " | " << mav_cells(r->mav_error_m) << " | "
             << mav_cells(Vector3<double>(row.mav[0], row.mav[1], row.mav[2])) << " |\n";
      table.push_back({{"kp", row.gain},
                       {"ki", row.gain},
                       {"mode", mode},
                       {"mav_error_m", {r->mav_error_m(0), r->mav_error_m(1), r->mav_error_m(2)}},
                       {"paper_mav_error_m", {row.mav[0], row.mav[1], row.mav[2]}}});
    }
  }
  rep.json["table1"] = table;
}

void table2(Reproduction& rep) {
  nlohmann::json table = nlohmann::json::array();
  rep.md << "\n## Table 2: NTOA, point obstacle, constant noise [0.10, 0.15, 0.20] m/s (continuous)\n\n"
         << "| kP = kI | MAV e_X | MAV e_Y | MAV e_Z | paper e_X | paper e_Y | paper e_Z | worst deviation "
            "|\n|---|---|---|---|---|---|---|---|\n";
  for (const PaperRow& row : kTable2) {
    const RunResult* r = rep.run("point_ntoa_constant_continuous_k" + gain_tag(row.gain));
    double worst = 0;
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(r->mav_error_m(i) / row.mav[i] - 1.0));
    rep.md << "| " << gain_tag(row.gain) << " | " << mav_cells(r->mav_error_m) << " | "
           << mav_cells(Vector3<double>(row.mav[0], row.mav[1], row.mav[2])) << " | " << fmt("%.1f %%", 100 * worst)
           << " |\n";
    table.push_back({{"kp", row.gain},
                     {"ki", row.gain},
                     {"mav_error_m", {r->mav_error_m(0), r->mav_error_m(1), r->mav_error_m(2)}},
                     {"paper_mav_error_m", {row.mav[0], row.mav[1], row.mav[2]}},
                     {"worst_relative_deviation", worst}});
    rep.checks.push_back({"Table 2, kP = kI = " + gain_tag(row.gain) + ": every MAV within 10 % of the paper (" +
                              fmt("%.1f %%", 100 * worst) + ")",
                          worst <= 0.10});
  }
  rep.json["table2"] = table;
}

void theorem4(Reproduction& rep) {
  Scenario point;
  builtin_scenario("point", point);
  const RunResult* tv = rep.run("point_ntoa_time-varying_continuous_k1000");
  const double bound = theorem4_bound(1e3, 1e3, point.noise(NoiseKind::time_varying).max_abs_component());
  // Steady state: the second half of the run, after the transient of the fast pole has long decayed.
  double steady = 0;
  for (const Sample& s : tv->samples) {
    if (s.t_s >= 0.5 * point.path.duration_s) steady = std::max(steady, s.error_m.norm());
  }
  rep.json["theorem4"] = {{"kp", 1e3},
                          {"ki", 1e3},
                          {"bound_m", bound},
                          {"observed_max_error_m", steady},
                          {"observed_max_error_whole_run_m", tv->max_error_norm_m}};
  rep.md << "\n## Theorem 4: time-varying noise 0.2 [sin t, sin 2t, sin 3t] m/s, kP = kI = 1e3\n\n"
         << "Bound 2 sqrt(m / (kP^2 - 4 kI)) max|delta_i| = " << fmt("%.3e", bound)
         << " m;\nobserved steady-state max |e| " << fmt("%.3e", steady) << " m (whole run "
         << fmt("%.3e", tv->max_error_norm_m) << " m).\n";
  rep.checks.push_back(
      {"Theorem 4: steady-state |e| " + fmt("%.2e", steady) + " m under the bound " + fmt("%.2e", bound) + " m",
       steady < bound});
}

// MVN's violation is an expected outcome (safety_violation), not a failure of the reproduction.
void distance_checks(Reproduction& rep) {
  Scenario point;
  builtin_scenario("point", point);
  const auto clear = [&](const std::string& id) {
    const RunResult* r = rep.run(id);
    return r->outcome == Outcome::ok && r->min_distance_m > point.safety_distance_m;
  };
  for (const char* scene : {"point", "window"}) {
    const RunResult* mvn = rep.run(std::string(scene) + "_mvn_zero_continuous");
    rep.checks.push_back({std::string("MVN violates 0.05 m in the ") + scene + " scene (outcome " +
                              to_string(mvn->outcome) + ", min d_m " + fmt("%.4f", mvn->min_distance_m) + " m)",
                          mvn->outcome == Outcome::safety_violation && mvn->min_distance_m < point.safety_distance_m});
    rep.checks.push_back({std::string("Lee & Buss keeps d_m > 0.05 m, ") + scene + ", zero noise",
                          clear(std::string(scene) + "_lee-buss_zero_continuous")});
  }
  for (const auto& e : rep.ex) {
    if (e.scheme == SchemeKind::ntoa && !e.extended)
      rep.checks.push_back({"NTOA keeps d_m > 0.05 m: " + e.id, clear(e.id)});
  }
  const RunResult* lb_const = rep.run("point_lee-buss_constant_continuous");
  const RunResult* ntoa_const = rep.run("point_ntoa_constant_continuous_k1000");
  rep.checks.push_back(
      {"Lee & Buss under constant noise: outcome " + std::string(to_string(lb_const->outcome)) + ", final |e| " +
           fmt("%.2e", lb_const->final_error_norm_m) + " m >= 100x NTOA's " +
           fmt("%.2e", ntoa_const->final_error_norm_m) + " m",
       lb_const->outcome == Outcome::diverged && lb_const->final_error_norm_m >= 100 * ntoa_const->final_error_norm_m});
}

void all_runs_table(Reproduction& rep) {
  rep.md << "\n## All runs\n\n| run | MAV e_X | MAV e_Y | MAV e_Z | final abs e | min d_m | below 0.05 m during (s) | "
            "note |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    if (rep.ex[i].extended) continue;
    const RunResult& r = rep.runs[i];
    std::string intervals;
    for (const auto& iv : r.collision_intervals_s) intervals += fmt("[%.2f, ", iv[0]) + fmt("%.2f] ", iv[1]);
    rep.md << "| " << rep.ex[i].id << " | " << mav_cells(r.mav_error_m) << " | " << fmt("%.2e", r.final_error_norm_m)
           << " | " << fmt("%.4f", r.min_distance_m) << " | " << intervals << " | "
           << (r.failed ? "failed: " + r.reason : (r.gains_mapped ? "pole-matched gains" : "")) << " |\n";
  }
}

bool rounding_section(const std::string& out_dir, Reproduction& rep) {
  std::printf("[rounding] ten circles, MVN / Lee & Buss / NTOA in Q31.32 and in double ... ");
  std::fflush(stdout);
  const std::string rounding_csv = (fs::path(out_dir) / "runs" / "rounding.csv").string();
  const std::vector<RoundingRow> rounding = rounding_experiment(rounding_csv);
  std::printf("done\n");
  std::string plot_error;
  if (!run_plot_script("plot_rounding.py",
                       {"--csv", rounding_csv, "--out", (fs::path(out_dir) / "figures" / "rounding.png").string()},
                       plot_error)) {
    std::fprintf(stderr, "ntoa-sim: %s\n", plot_error.c_str());
    return false;
  }
  rep.md << "\n## Rounding noise: the Q31.32 controller against the double one, ten circles (100 s, 1 kHz)\n\n"
         << "max |e_fixed(t) - e_double(t)|: what fixed-point rounding alone did to each scheme's error.\n\n"
         << "| scheme | first circle | last circle | whole run | note |\n|---|---|---|---|---|\n";
  rep.json["rounding"] = nlohmann::json::array();
  for (const RoundingRow& row : rounding) {
    rep.md << "| " << row.scheme << " | " << fmt("%.2e", row.first_circle_m) << " | " << fmt("%.2e", row.last_circle_m)
           << " | " << fmt("%.2e", row.overall_m) << " | " << row.note << " |\n";
    rep.json["rounding"].push_back({{"scheme", row.scheme},
                                    {"first_circle_m", row.first_circle_m},
                                    {"last_circle_m", row.last_circle_m},
                                    {"overall_m", row.overall_m},
                                    {"end_s", row.end_s}});
    const bool feedback = row.scheme == "ntoa";
    rep.checks.push_back(
        {"rounding, " + row.scheme + ": deviation " + (feedback ? "stays bounded" : "drifts") + " (first circle " +
             fmt("%.2e", row.first_circle_m) + " m, last " + fmt("%.2e", row.last_circle_m) + " m)",
         // Feedback-free schemes: nothing pulls the deviation back, so it is larger at the end than in
         // the first circle. (With the cold-started SVD MVN grew 3.2x here; with the warm-started one,
         // whose rounding is smaller, 1.2x: the growth factor depends on the rounding, docs/reproduction.md.)
         feedback ? row.last_circle_m <= 1.5 * row.first_circle_m && row.overall_m < 1e-8
                  : row.last_circle_m > row.first_circle_m});
  }
  rep.md << "\n![rounding](figures/rounding.png)\n";
  return true;
}

// The damper runs of the paper's scenes: d_m >= d_s - margin, no infeasible or unsolved step.
void damper_scene_checks(Reproduction& rep) {
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    if (rep.ex[i].avoidance != AvoidanceMode::damper) continue;
    const RunResult& r = rep.runs[i];
    const double floor = r.damper.safe_m - r.clearance_margin.margin_m;
    rep.extended_checks.push_back({"damper keeps d_m >= d_s - margin: " + rep.ex[i].id + " (min d_m " +
                                       fmt("%.6f", r.min_distance_m) + " m, margin " +
                                       fmt("%.1e", r.clearance_margin.margin_m) + " m, MAV e " +
                                       fmt("%.2e", r.mav_error_m.maxCoeff()) + " m)",
                                   !r.failed && r.clearance_margin.valid && r.min_distance_m >= floor &&
                                       r.clearance_infeasible_steps == 0 && r.clearance_unsolved_steps == 0});
  }
}

// The extended runs' table and checks: for each scene MVN comes closer than the safety distance at zero
// noise, and NTOA keeps it (outcome ok) at every noise.
void extended_section(Reproduction& rep) {
  if (rep.ex.back().extended == false) return;
  rep.md
      << "\n## Extended experiments: other arms and the pose task (not the paper's)\n\n"
      << "Discrete 1 kHz, double. kP = kI = 10 at zero noise, 1e3 under noise (pole-matched; the pose task's "
         "rotational "
         "gains equal them); the noise of eq. (7) acts on the position rows.\n\n"
      << "| run | max MAV e (m) | max MAV e_o (rad) | final abs e | min d_m | outcome |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rep.ex.size(); ++i) {
    if (!rep.ex[i].extended) continue;
    const RunResult& r = rep.runs[i];
    rep.md << "| " << rep.ex[i].id << " | " << fmt("%.3e", r.mav_error_m.maxCoeff()) << " | "
           << (r.task == "pose" ? fmt("%.3e", r.mav_orientation_error_rad.maxCoeff()) : std::string("-")) << " | "
           << fmt("%.2e", r.final_error_norm_m) << " | " << fmt("%.4f", r.min_distance_m) << " | "
           << to_string(r.outcome) << (r.outcome == Outcome::ok ? "" : ": " + r.reason) << " |\n";
  }
  for (const char* scene_name : kExtendedScenarioNames) {
    const std::string name = scene_name;
    const double safety = scene_of(name).safety_distance_m;
    const RunResult* mvn = rep.run(name + "_mvn_zero_discrete");
    rep.extended_checks.push_back({"MVN comes within " + fmt("%.2f", safety) + " m: " + name + " (min d_m " +
                                       fmt("%.4f", mvn->min_distance_m) + " m)",
                                   mvn->outcome == Outcome::safety_violation});
    for (const char* noise : {"zero_discrete_k10", "constant_discrete_k1000", "time-varying_discrete_k1000"}) {
      const RunResult* r = rep.run(name + "_ntoa_" + noise);
      rep.extended_checks.push_back({"NTOA keeps d_m > " + fmt("%.2f", safety) + " m: " + name + ", " + noise +
                                         " (min d_m " + fmt("%.4f", r->min_distance_m) + " m, outcome " +
                                         to_string(r->outcome) + ")",
                                     r->outcome == Outcome::ok && r->min_distance_m > safety});
    }
  }
  damper_scene_checks(rep);
}

// The clearance family (clearance_study.hpp): per arm and noise, how often the paper's escape comes below d_s,
// whether the damper keeps d_s minus its margin in every run it finds feasible, and what each costs in
// tracking; a CSV and a figure of every placement.
constexpr std::uint64_t kClearanceSeed = 19;
constexpr int kClearancePlacementsPerArm = 50;

struct FamilyCell {
  int runs = 0, escape_below = 0, damper_below_margin = 0, damper_infeasible = 0, failed = 0, vacuous_margin = 0;
  double escape_min = 1e9, damper_slack_min = 1e9, margin_max = 0, escape_mav_max = 0, damper_mav_max = 0;
  double escape_mav_sum = 0, damper_mav_sum = 0;
};

FamilyCell family_cell(const ClearanceStudy& st, const std::string& arm, std::size_t noise) {
  FamilyCell c;
  const double ds = st.safety_distance_m;
  for (const StudyPlacement& p : st.kept) {
    if (p.arm != arm) continue;
    const StudyRun &e = p.escape[noise], &d = p.damper[noise];
    ++c.runs;
    c.failed += (e.failed || d.failed) ? 1 : 0;
    c.escape_below += e.min_distance_m < ds ? 1 : 0;
    c.escape_min = std::min(c.escape_min, e.min_distance_m);
    c.escape_mav_max = std::max(c.escape_mav_max, e.mav_error_m);
    c.escape_mav_sum += e.mav_error_m;
    c.damper_mav_sum += d.mav_error_m;
    c.damper_mav_max = std::max(c.damper_mav_max, d.mav_error_m);
    if (d.infeasible_steps > 0 || d.unsolved_steps > 0 || d.failed) {
      ++c.damper_infeasible;
      continue;
    }
    c.damper_below_margin += d.min_distance_m < ds - d.margin_m ? 1 : 0;
    c.damper_slack_min = std::min(c.damper_slack_min, d.min_distance_m - ds);
    c.margin_max = std::max(c.margin_max, d.margin_m);
    c.vacuous_margin += d.margin_m >= ds ? 1 : 0;
  }
  return c;
}

bool write_family_csv(const ClearanceStudy& st, const std::string& path) {
  std::ofstream f(path);
  f << "arm,shape,noise,mvn_d_m,escape_d_m,damper_d_m,damper_margin_m,damper_infeasible_steps,damper_unsolved_steps,"
       "damper_rows_dropped_steps,escape_mav_m,damper_mav_m\n";
  for (const StudyPlacement& p : st.kept) {
    for (std::size_t k = 0; k < kStudyNoises.size(); ++k) {
      f << p.arm << "," << p.shape << "," << to_string(kStudyNoises[k]) << "," << fmt("%.6g", p.mvn_min_distance_m)
        << "," << fmt("%.6g", p.escape[k].min_distance_m) << "," << fmt("%.6g", p.damper[k].min_distance_m) << ","
        << fmt("%.3g", p.damper[k].margin_m) << "," << p.damper[k].infeasible_steps << "," << p.damper[k].unsolved_steps
        << "," << p.damper[k].dropped_row_steps << "," << fmt("%.4g", p.escape[k].mav_error_m) << ","
        << fmt("%.4g", p.damper[k].mav_error_m) << "\n";
    }
  }
  return static_cast<bool>(f);
}

// Each kept placement's obstacle as a scenario file's obstacle (docs/scenarios.md): a run of one of them
// is `ntoa-sim run` of a scene with that obstacle.
nlohmann::json scenario_obstacle(const Obstacle<double>& o) {
  const auto v = [](const Vector3<double>& x) { return nlohmann::json::array({x(0), x(1), x(2)}); };
  const auto& e = o.edges;
  if (o.kind == ObstacleKind::point) return {{"type", "point"}, {"position_m", v(e[0].a_m)}};
  if (o.kind == ObstacleKind::segment) return {{"type", "segment"}, {"a_m", v(e[0].a_m)}, {"b_m", v(e[0].b_m)}};
  return {{"type", "window"}, {"corners_m", {v(e[0].a_m), v(e[1].a_m), v(e[2].a_m), v(e[3].a_m)}}};
}

bool write_family_obstacles(const ClearanceStudy& st, const std::string& path) {
  nlohmann::json list = nlohmann::json::array();
  for (const StudyPlacement& p : st.kept)
    list.push_back({{"arm", p.arm}, {"shape", p.shape}, {"obstacle", scenario_obstacle(p.obstacle)}});
  std::ofstream f(path);
  f << list.dump(1) << "\n";
  return static_cast<bool>(f);
}

bool clearance_section(const std::string& out_dir, Reproduction& rep) {
  if (rep.ex.back().extended == false) return true;
  const ClearanceStudy st = run_clearance_study(kClearanceSeed, kClearancePlacementsPerArm);
  const std::string csv = (fs::path(out_dir) / "runs" / "clearance_family.csv").string();
  std::string error;
  if (!write_family_csv(st, csv) ||
      !write_family_obstacles(st, (fs::path(out_dir) / "runs" / "clearance_family_obstacles.json").string()) ||
      !run_plot_script("plot_clearance.py",
                       {"--csv", csv, "--safety", fmt("%g", st.safety_distance_m), "--out",
                        (fs::path(out_dir) / "figures" / "clearance_family.png").string()},
                       error)) {
    std::fprintf(stderr, "ntoa-sim: clearance family: %s\n", error.empty() ? "cannot write the CSV" : error.c_str());
    return false;
  }
  rep.md << "\n## Guaranteed clearance: the damper beside the escape over random obstacles (not the paper's)\n\n"
         << st.kept.size() << " placements kept of " << st.candidates << " candidates (seed " << st.seed << "; "
         << st.cleared_by_mvn << " discarded because MVN clears them, " << st.start_too_close
         << " because the start is within 0.06 m). NTOA kP = kI = 1e3, "
         << "1 kHz discrete, double; escape: the paper's d1, d2, v0, kappa; damper: xi 0.5 m/s, d_i' 0.20 m, d_s 0.05 "
            "m. The noise "
         << "of eq. (7) enters v_task (the paper's model), inside the command the damper constrains. Feasible: no "
         << "`clearance_infeasible` or `clearance_unsolved` step, not cut short. A margin >= d_s (from a run's largest "
            "joint speeds) is a "
         << "valid bound that says nothing; such runs are counted.\n\n"
         << "| arm | noise | runs | escape below d_s | escape min d_m | damper feasible runs below d_s - margin | "
            "damper runs infeasible or cut short "
            "| damper min d_m - d_s | largest margin | margins >= d_s | mean / max MAV e, escape | mean / max MAV e, "
            "damper |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int below = 0, feasible = 0, kept = static_cast<int>(st.kept.size());
  for (const char* arm : {"pa10", "panda"}) {
    for (std::size_t k = 0; k < kStudyNoises.size(); ++k) {
      const FamilyCell c = family_cell(st, arm, k);
      below += c.damper_below_margin;
      feasible += c.runs - c.damper_infeasible;
      rep.md << "| " << arm << " | " << to_string(kStudyNoises[k]) << " | " << c.runs << " | " << c.escape_below << " ("
             << fmt("%.0f", 100.0 * c.escape_below / std::max(c.runs, 1)) << " %) | " << fmt("%.4f", c.escape_min)
             << " | " << c.damper_below_margin << " | " << c.damper_infeasible << " | "
             << fmt("%.2e", c.damper_slack_min) << " | " << fmt("%.1e", c.margin_max) << " | " << c.vacuous_margin
             << " | " << fmt("%.2e", c.escape_mav_sum / std::max(c.runs, 1)) << " / " << fmt("%.2e", c.escape_mav_max)
             << " | " << fmt("%.2e", c.damper_mav_sum / std::max(c.runs, 1)) << " / " << fmt("%.2e", c.damper_mav_max)
             << " |\n";
    }
  }
  rep.md << "\n![clearance family](figures/clearance_family.png)\n";
  rep.extended_checks.push_back(
      {"clearance family: at least 100 placements kept (" + std::to_string(kept) + ")", kept >= 100});
  rep.extended_checks.push_back({"damper keeps d_m >= d_s - margin in every feasible run (" + std::to_string(feasible) +
                                     " runs, " + std::to_string(below) + " below)",
                                 below == 0 && feasible > 0});
  rep.json["clearance_family"] = {{"seed", st.seed},
                                  {"kept", kept},
                                  {"candidates", st.candidates},
                                  {"feasible_damper_runs", feasible},
                                  {"damper_runs_below_margin", below}};
  return true;
}

// The cell experiments (cell_study.hpp): per cell scene d(t) of the damper over the bus, MVN and the
// paper's escape in runs/cell_distance.csv and figures/cell_distance.png; the 100 Hz setpoints and the
// silences in a table.
bool write_cell_csv(const std::vector<CellSceneStudy>& scenes, const std::string& path) {
  std::ofstream f(path);
  f << "scene,t_s,damper_m,mvn_m,escape_m\n";
  for (const CellSceneStudy& st : scenes) {
    const std::size_t n = std::min({st.damper.samples.size(), st.mvn.samples.size(), st.escape.samples.size()});
    for (std::size_t i = 0; i < n; ++i) {
      f << st.scenario.name << "," << fmt("%.3f", st.damper.samples[i].t_s) << ","
        << fmt("%.6g", st.damper.samples[i].min_distance_m) << "," << fmt("%.6g", st.mvn.samples[i].min_distance_m)
        << "," << fmt("%.6g", st.escape.samples[i].min_distance_m) << "\n";
    }
  }
  return static_cast<bool>(f);
}

void cell_scene_rows(const std::vector<CellSceneStudy>& scenes, Reproduction& rep) {
  rep.md << "| scene | damper over the bus: min d_m (double / Q31.32) | damper, direct | margin | MVN | the paper's "
            "escape | setpoints / updates taken |\n"
         << "|---|---|---|---|---|---|---|\n";
  for (const CellSceneStudy& st : scenes) {
    const std::string& name = st.scenario.name;
    const double floor = st.scenario.damper.safe_m - st.damper.clearance_margin.margin_m;
    rep.md << "| " << name << " | " << fmt("%.4f", st.damper.min_distance_m) << " / "
           << fmt("%.4f", st.damper_fixed.min_distance_m) << " m | " << fmt("%.4f", st.direct.min_distance_m) << " m | "
           << fmt("%.4f", st.damper.clearance_margin.margin_m) << " m | " << fmt("%.4f", st.mvn.min_distance_m)
           << " m | " << fmt("%.4f", st.escape.min_distance_m) << " m | " << st.damper.bus.setpoints_accepted << " / "
           << st.damper.bus.obstacle_updates_accepted << " |\n";
    for (const RunResult* r : {&st.damper, &st.damper_fixed}) {
      rep.extended_checks.push_back(
          {"cell, " + name + ", " + r->scalar + ": the damper over the bus keeps d_m >= d_s - margin (" +
               fmt("%.4f", r->min_distance_m) + " m >= " + fmt("%.4f", floor) + " m), 0 unsafe, 0 refused",
           r->outcome == Outcome::ok && r->min_distance_m >= floor && r->bus.unsafe_commands == 0 &&
               r->bus.detected_total == 0});
    }
    rep.extended_checks.push_back(
        {"cell, " + name + ": MVN comes below d_s (" + fmt("%.4f", st.mvn.min_distance_m) + " m)",
         st.mvn.min_distance_m < st.scenario.damper.safe_m});
    rep.json["cell_scenes"].push_back({{"scene", name},
                                       {"damper", to_json(st.damper)},
                                       {"damper_fixed", to_json(st.damper_fixed)},
                                       {"direct", to_json(st.direct)},
                                       {"mvn", to_json(st.mvn)},
                                       {"escape", to_json(st.escape)}});
  }
}

void cell_timing_rows(const CellTimingStudy& st, Reproduction& rep) {
  const RunResult &bus = st.setpoints_bus, &direct = st.setpoints_direct;
  double ratio = 0;
  for (int i = 0; i < 3; ++i) ratio = std::max(ratio, bus.mav_error_m(i) / direct.mav_error_m(i));
  rep.md << "\nThe paper's point scene from 100 Hz setpoints over the bus: MAV e " << mav_cells(bus.mav_error_m)
         << " m against " << mav_cells(direct.mav_error_m) << " m for the 1 kHz direct run (" << fmt("%.4f", ratio)
         << "x, target 2x).\n\n"
         << "| node silent from " << fmt("%.1f", CellTimingStudy::kSilentFromS)
         << " s (pa10_moving_point) | stop at | fault | documented window | unsafe commands |\n"
         << "|---|---|---|---|---|\n";
  rep.extended_checks.push_back(
      {"cell: 100 Hz setpoints over the bus track within 2x the 1 kHz direct run's MAV (" + fmt("%.4f", ratio) + "x)",
       bus.outcome == Outcome::ok && ratio <= 2.0});
  const struct {
    const char* node;
    const RunResult& r;
    StopWindow window;
    const char* fault;
  } rows[] = {{"planner", st.planner_silent, st.planner_window, "setpoint_stale"},
              {"perception", st.perception_silent, st.perception_window, "obstacle_stale"}};
  for (const auto& row : rows) {
    const std::string window = fmt("(%.3f, ", row.window.after_s) + fmt("%.3f] s", row.window.until_s);
    rep.md << "| " << row.node << " | " << fmt("%.3f s", row.r.bus.safe_stop_at_s) << " | " << row.r.bus.fault_reason
           << " | " << window << " | " << row.r.bus.unsafe_commands << " |\n";
    rep.extended_checks.push_back(
        {std::string("cell: a silent ") + row.node + " stops the arm (" + row.r.bus.fault_reason + ") at " +
             fmt("%.3f s", row.r.bus.safe_stop_at_s) + ", within " + window + ", 0 unsafe",
         row.r.outcome == Outcome::safe_stop && row.r.bus.fault_reason == row.fault &&
             row.window.contains(row.r.bus.safe_stop_at_s) && row.r.bus.unsafe_commands == 0});
  }
  rep.json["cell_timing"] = {{"setpoints_bus", to_json(bus)},
                             {"setpoints_direct", to_json(direct)},
                             {"mav_ratio", ratio},
                             {"planner_silent", to_json(st.planner_silent)},
                             {"perception_silent", to_json(st.perception_silent)}};
}

bool cell_section(const std::string& out_dir, Reproduction& rep) {
  if (rep.ex.back().extended == false) return true;
  std::printf("[cell] moving obstacles and setpoints over the bus: %zu scenes, damper / MVN / escape ... ",
              kCellScenarioNames.size());
  std::fflush(stdout);
  std::vector<CellSceneStudy> scenes;
  for (const char* name : kCellScenarioNames) scenes.push_back(run_cell_scene(name, 1e-2));
  const CellTimingStudy timing = run_cell_timing();
  std::printf("done\n");
  const std::string csv = (fs::path(out_dir) / "runs" / "cell_distance.csv").string();
  std::string error;
  if (!write_cell_csv(scenes, csv) ||
      !run_plot_script("plot_cell.py",
                       {"--csv", csv, "--safety", fmt("%g", scenes.front().scenario.damper.safe_m), "--out",
                        (fs::path(out_dir) / "figures" / "cell_distance.png").string()},
                       error)) {
    std::fprintf(stderr, "ntoa-sim: cell experiments: %s\n", error.empty() ? "cannot write the CSV" : error.c_str());
    return false;
  }
  rep.md << "\n## The cell's inputs: moving obstacles and setpoints over the bus (not the paper's)\n\n"
         << "1 kHz discrete; the planner's TASK_SETPOINT and the perception's OBSTACLE_UPDATE frames at 100 Hz over "
            "the loopback bus; "
         << "NTOA kP = kI = 10; d_m measured against the obstacles' true motion. The damper is told each obstacle's "
            "velocity, "
         << "MVN and the escape take the same frames.\n\n";
  rep.json["cell_scenes"] = nlohmann::json::array();
  cell_scene_rows(scenes, rep);
  cell_timing_rows(timing, rep);
  rep.md << "\n![cell distance](figures/cell_distance.png)\n";
  return true;
}

int write_checks(const char* title, const std::vector<Check>& checks, Reproduction& rep, nlohmann::json& json_checks) {
  rep.md << "\n## " << title << "\n\n";
  int failures = 0;
  for (const Check& c : checks) {
    rep.md << "- " << (c.passed ? "PASS" : "**FAIL**") << ": " << c.what << "\n";
    json_checks.push_back({{"check", c.what}, {"passed", c.passed}});
    failures += c.passed ? 0 : 1;
  }
  return failures;
}

// The checks and figures sections, reproduce.json and tables.md; returns the number of failed checks.
int write_results(const std::string& out_dir, Reproduction& rep) {
  nlohmann::json json_checks = nlohmann::json::array();
  int failures = write_checks("Checks", rep.checks, rep, json_checks);
  if (!rep.extended_checks.empty()) {
    nlohmann::json extended = nlohmann::json::array();
    failures += write_checks("Extended checks (not the paper's)", rep.extended_checks, rep, extended);
    rep.json["extended_checks"] = extended;
  }
  rep.md << "\n## Figures\n\n";
  for (const auto& e : rep.ex) {
    if (!e.figure.empty()) rep.md << "### " << e.figure << "\n\n![" << e.figure << "](figures/" << e.id << ".png)\n\n";
  }
  rep.json["checks"] = json_checks;
  std::ofstream(fs::path(out_dir) / "reproduce.json") << rep.json.dump(2) << "\n";
  std::ofstream(fs::path(out_dir) / "tables.md") << rep.md.str();
  return failures;
}

}  // namespace

int reproduce(const std::string& out_dir, bool extended) {
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  fs::create_directories(fs::path(out_dir) / "figures", ec);
  if (ec) {
    std::fprintf(stderr, "ntoa-sim: cannot create output folder '%s': %s\n", out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  Reproduction rep(extended);
  const auto started = std::chrono::steady_clock::now();
  if (!run_experiments(out_dir, rep)) return 2;
  table1(rep);
  table2(rep);
  theorem4(rep);
  distance_checks(rep);
  all_runs_table(rep);
  if (!rounding_section(out_dir, rep)) return 2;
  extended_section(rep);
  if (!clearance_section(out_dir, rep)) return 2;
  if (!cell_section(out_dir, rep)) return 2;
  const int failures = write_results(out_dir, rep);
  std::printf("%zu runs in %.1f s; %zu checks, %d failed; wrote %s/reproduce.json, tables.md, figures/\n",
              rep.ex.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
              rep.checks.size() + rep.extended_checks.size(), failures, out_dir.c_str());
  for (const auto* list : {&rep.checks, &rep.extended_checks}) {
    for (const Check& c : *list) {
      if (!c.passed) std::printf("FAIL: %s\n", c.what.c_str());
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace ntoa::sim
