// SPDX-License-Identifier: Apache-2.0
// paper_experiments.hpp (ntoa-sim internals) - the runs `ntoa-sim reproduce` makes: each experiment of the
// paper's section 4 (scene, scheme, noise, mode, gain, the figure it draws) and with --extended those beyond
// the paper; the paper's Table 1 and Table 2 they are compared with.
#pragma once

#include <string>
#include <vector>

#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim::reproduction {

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
Scenario scene_of(const std::string& name);

// The paper's Table 1 (zero noise) and Table 2 (constant noise), MAV of e_X, e_Y, e_Z in m.
struct PaperRow {
  double gain;
  double mav[3];
};
inline constexpr PaperRow kTable1[] = {{10, {4.874e-6, 3.449e-6, 2.741e-6}},
                                       {100, {4.138e-7, 1.052e-6, 9.202e-7}},
                                       {1000, {2.392e-7, 3.708e-7, 4.321e-7}}};
inline constexpr PaperRow kTable2[] = {{1e3, {9.457e-5, 1.419e-4, 1.893e-4}},
                                       {1e4, {9.466e-6, 1.421e-5, 1.893e-5}},
                                       {1e5, {9.441e-7, 1.425e-6, 1.907e-6}}};

// A gain as the experiments' ids and captions write it ("%g": 10, 1000, 1e+04).
std::string gain_tag(double g);

// The paper's experiments in the order they run, then with `extended` the runs beyond it.
std::vector<Experiment> experiments(bool extended);

}  // namespace ntoa::sim::reproduction
