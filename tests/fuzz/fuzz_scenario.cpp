// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the simulator's scenario-file parser (JSON in, Scenario or a one-line error out). Property:
// it never crashes or throws out, a failure always says why in one line, and a scenario it accepts is one
// the controller accepts too (its robot, parameters and obstacles configure without error).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "ntoa/sim/scenario.hpp"
#include "ntoa/sim/simulator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ntoa::sim::Scenario scenario;
  std::string error;
  if (!ntoa::sim::parse_scenario(text, "fuzz", scenario, error)) {
    NTOA_FUZZ_CHECK(!error.empty() && error.find('\n') == std::string::npos);
    return 0;
  }
  ntoa::ObstacleSet<double, ntoa::sim::kMaxObstacles> obstacles;
  for (const auto& o : scenario.obstacles) NTOA_FUZZ_CHECK(obstacles.add(o));
  ntoa::sim::RunResult unused;
  const auto params = ntoa::sim::resolve_params(scenario, ntoa::sim::RunOptions{}, unused);
  scenario.visit_arm([&](const auto& model) {
    ntoa::cell::visit_task(scenario.task, [&](auto task) {
      using Controller = ntoa::NtoaController<std::decay_t<decltype(model)>, ntoa::sim::kMaxObstacles,
                                              decltype(task)::value, ntoa::controller_feature::kAll>;
      // A pose task on a 6-joint arm with the escape on: the simulator refuses the run by name before it
      // configures a controller (no null space is left), so the controller's refusal is the expected one.
      const bool refused_by_the_run = !Controller::kHasNullSpace && params.uses_escape();
      Controller controller;
      NTOA_FUZZ_CHECK((controller.configure(model, params, obstacles) == ntoa::ConfigStatus::ok) != refused_by_the_run);
    });
  });
  return 0;
}
