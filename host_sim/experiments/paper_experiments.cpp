// SPDX-License-Identifier: Apache-2.0
// paper_experiments.cpp - the experiment list of the reproduction (paper_experiments.hpp).
#include "experiments/paper_experiments.hpp"

#include <cstdio>
#include <stdexcept>

namespace ntoa::sim::reproduction {

Scenario scene_of(const std::string& name) {
  Scenario sc;
  if (builtin_scenario(name, sc) || extended_scenario(name, sc)) return sc;
  throw std::logic_error("no scene " + name);
}

std::string gain_tag(double g) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%g", g);
  return buf;
}

namespace {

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

}  // namespace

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

}  // namespace ntoa::sim::reproduction
