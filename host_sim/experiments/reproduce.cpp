// SPDX-License-Identifier: Apache-2.0
// reproduce.cpp - `ntoa-sim reproduce` (reproduce.hpp): every experiment run with a progress line and its
// figure drawn, the sections of reproduction.hpp in turn, then the checks, reproduce.json and tables.md.
#include "experiments/reproduce.hpp"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "experiments/reproduction.hpp"
#include "ntoa/sim/report.hpp"

namespace ntoa::sim {

namespace fs = std::filesystem;

namespace reproduction {

const RunResult* Reproduction::run(const std::string& id) const {
  for (std::size_t i = 0; i < ex.size(); ++i) {
    if (ex[i].id == id) return &runs[i];
  }
  return nullptr;
}

std::string fmt(const char* f, ...) {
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

namespace {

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
}  // namespace reproduction

int reproduce(const std::string& out_dir, bool extended) {
  using namespace reproduction;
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
