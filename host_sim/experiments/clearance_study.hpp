// SPDX-License-Identifier: Apache-2.0
// clearance_study.hpp (ntoa-sim internals) - the clearance family of random obstacles for `reproduce
// --extended`: points, segments and windows placed within 0.01-0.04 m of a link of the arm's MVN motion
// along its circle (PA10 and Panda, position task), seeded; a placement MVN clears (d_m >= the safety
// distance) or that the start configuration is already within 0.06 m of is discarded. Each kept placement
// runs NTOA (kP = kI = 1e3, 1 kHz discrete, double) with the paper's escape and with the damper (d_s = the
// safety distance 0.05 m), at zero, constant and time-varying noise.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim {

inline constexpr std::array<NoiseKind, 3> kStudyNoises{{NoiseKind::zero, NoiseKind::constant, NoiseKind::time_varying}};

struct StudyRun {
  double min_distance_m = 0;
  double mav_error_m = 0;      // max over the axes
  double margin_m = 0;         // the damper's (clearance_margin_m); 0 for the escape
  long infeasible_steps = 0;   // the damper's clearance_infeasible steps
  long unsolved_steps = 0;     // its clearance_unsolved steps (the solver's iteration cap)
  long dropped_row_steps = 0;  // its clearance_rows_dropped steps
  bool failed = false;         // cut short (diverged, joint limits) or refused
};

struct StudyPlacement {
  std::string arm, shape;
  Obstacle<double> obstacle{};
  double mvn_min_distance_m = 0;
  std::array<StudyRun, 3> escape{}, damper{};  // per kStudyNoises
};

struct ClearanceStudy {
  std::uint64_t seed = 0;
  double safety_distance_m = 0.05;
  std::vector<StudyPlacement> kept;
  int candidates = 0, cleared_by_mvn = 0, start_too_close = 0;
};

// `per_arm` kept placements for each arm (at most 8 x per_arm candidates each); progress on stdout.
ClearanceStudy run_clearance_study(std::uint64_t seed, int per_arm);

}  // namespace ntoa::sim
