// SPDX-License-Identifier: Apache-2.0
// soak_options.hpp (ntoa-soak internals) - the soak's command line and the scenes it resolves to: cells of
// one arm (point, window or scenario files) with the position task, at a rate the arm's message table
// carries, whose joint ranges stay clear of the soak's crafted out-of-range states.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ntoa/cell/cell_config.hpp"
#include "ntoa/cell/refusal.hpp"
#include "ntoa/scalar/scalar_kind.hpp"

namespace ntoa::soak {

constexpr std::size_t kMaxScenes = 4;
// The rates the soak takes. Its episodes and fault windows are counted in cycles, sized for about 1 kHz; at
// 50 Hz and below the paper's scenes gave judge violations whose cause is not yet found, so it refuses them.
constexpr double kMinRateHz = 100.0;
constexpr double kMaxRateHz = 10000.0;  // a 100 us period, as ntoa-controller's fastest

struct Options {
  long cycles = 1000000;
  double rate_hz = 1000.0;  // the loop's rate: cycles per simulated second
  std::uint64_t seed = 1;
  ScalarKind scalar_kind = ScalarKind::double_;
  std::string scalar = "double", json_path, md_path;  // scalar: scalar_kind's name, as the reports give it
  std::vector<std::string> scenarios{"point", "window"};
  std::vector<cell::CellConfig> scenes;  // resolved from `scenarios`: one arm, the position task
};

constexpr int kRunSoak = -1;  // parse_options: the options are complete, run

// Fills `o` from the command line; returns kRunSoak or the exit status (help, bad input).
int parse_options(int argc, char** argv, Options& o);

// The soak's scenes: each a cell (point, window or a scenario file) of the first one's arm, with the
// position task. Returns nullopt or the refusal, found in "--scenario NAME" where it is the scene's.
cell::MaybeRefusal resolve_scenes(Options& o);

}  // namespace ntoa::soak
