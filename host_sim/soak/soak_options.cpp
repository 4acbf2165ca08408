// SPDX-License-Identifier: Apache-2.0
// soak_options.cpp - ntoa-soak's options and the resolution of its scenes (soak_options.hpp).
#include "soak/soak_options.hpp"

#include <cstdio>
#include <type_traits>

#include "ntoa/app/loop_config.hpp"
#include "ntoa/cli/cli_support.hpp"
#include "soak/soak_faults.hpp"

namespace ntoa::soak {

int parse_options(int argc, char** argv, Options& o) {
  CLI::App app("ntoa-soak: the fault-injection soak of the control loop on the loopback bus (docs/reliability.md)",
               "ntoa-soak");
  cli::strict_options(app);
  app.footer("Exit status: 0 every invariant held, 1 one was violated, 2 bad input.");
  app.add_option("--cycles", o.cycles, "control cycles to run (default 1,000,000)")->check(CLI::Range(1L, 100000000L));
  app.add_option("--rate", o.rate_hz,
                 "control rate in Hz (default 1000; no faster than the arm's message table allows)")
      ->check(cli::number_in(kMinRateHz, kMaxRateHz));
  app.add_option("--seed", o.seed, "the seed of the fault schedule and the soak's own schedule (default 1)")
      ->check(cli::count());
  cli::add_scalar_option(app, o.scalar_kind);
  app.add_option(
         "--scenario", o.scenarios,
         "a scene, point, window or a scenario file (1 to 4, episodes take them in turn; default: point and window)")
      ->take_all();
  app.add_option("--json", o.json_path, "the summary as JSON")->check(cli::writable_file());
  app.add_option("--markdown", o.md_path, "the summary as a Markdown section (docs/reliability.md)")
      ->check(cli::writable_file());
  if (const int status = cli::parse(app, argc, argv); status >= 0) return status;
  o.scalar = to_string(o.scalar_kind);
  return kRunSoak;
}

namespace {

// nullopt unless a joint's range, widened by the loop's position margin, reaches the crafted out-of-range
// states; only a robot block's can, so the refusal names its joint ("robot.joints[j]").
cell::MaybeRefusal forged_state_refusal(const cell::CellConfig& c) {
  const double margin = app::LoopConfig{}.position_margin_rad;
  return c.visit_arm([&](const auto& model) -> cell::MaybeRefusal {
    for (int j = 0; j < std::decay_t<decltype(model)>::kJoints; ++j) {
      if (model.joint_min_rad(j) - margin > -kForgedFromRad && model.joint_max_rad(j) + margin < kForgedFromRad)
        continue;
      char line[160];
      std::snprintf(line, sizeof line,
                    "joint %d's range [%g, %g] rad reaches the soak's out-of-range states (|q| >= %g rad)", j + 1,
                    model.joint_min_rad(j), model.joint_max_rad(j), kForgedFromRad);
      return cell::Refusal::in_words("robot.joints[" + std::to_string(j) + "]", line);
    }
    return std::nullopt;
  });
}

}  // namespace

cell::MaybeRefusal resolve_scenes(Options& o) {
  using cell::Refusal;
  if (o.scenarios.size() > kMaxScenes)
    return Refusal{"--scenario", "at most " + std::to_string(kMaxScenes) + " scenes"};
  for (const std::string& name : o.scenarios) {
    cell::CellConfig c;
    std::string error;
    if (!cell::resolve_cell(name, c, error)) return Refusal::in_words("--scenario", error);
    const std::string scene = "--scenario " + name;
    if (c.task != cell::TaskKind::position) return Refusal{"task", "the soak runs the position task"}.within(scene);
    if (cell::MaybeRefusal rate = c.bus_rate_refusal(o.rate_hz, "--rate")) return rate->within(scene);
    if (cell::MaybeRefusal reach = forged_state_refusal(c)) return reach->within(scene);
    if (!o.scenes.empty() && !cell::same_arm(c, o.scenes.front())) {
      return Refusal::in_words("--scenario", "its arm (" + c.robot + ", " + std::to_string(c.joints()) +
                                                 " joints) is not the first scene's (" + o.scenes.front().robot + ", " +
                                                 std::to_string(o.scenes.front().joints()) +
                                                 " joints); one soak runs one arm")
          .within(scene);
    }
    o.scenes.push_back(c);
  }
  return std::nullopt;
}

}  // namespace ntoa::soak
