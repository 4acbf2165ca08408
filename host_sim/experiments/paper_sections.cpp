// SPDX-License-Identifier: Apache-2.0
// paper_sections.cpp - the reproduction's sections of the paper's claims (reproduction.hpp): Table 1,
// Table 2, Theorem 4's bound, the distance checks, the table of all runs and the rounding experiment.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "experiments/reproduction.hpp"
#include "ntoa/sim/report.hpp"

namespace ntoa::sim::reproduction {
namespace {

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

}  // namespace

namespace fs = std::filesystem;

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

}  // namespace ntoa::sim::reproduction
