// SPDX-License-Identifier: Apache-2.0
// clearance_study.cpp - the clearance family's runs (clearance_study.hpp): seeded obstacles near a link of the
// arm's MVN motion, and each placement MVN does not clear run by NTOA with the escape and with the damper.
#include "experiments/clearance_study.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ntoa/sim/splitmix64.hpp"

namespace ntoa::sim {
namespace {

constexpr double kGain = 1e3;
constexpr double kStartClearance_m = 0.06;

// The arm's scene without obstacles: the paper's PA10 circle, or the Panda's extended scene as a position task.
Scenario base_scene(const std::string& arm) {
  Scenario sc;
  const bool found = arm == "pa10" ? builtin_scenario("point", sc) : extended_scenario("panda_pose_point", sc);
  if (!found) throw std::logic_error("no base scene for " + arm);
  sc.task = cell::TaskKind::position;
  sc.obstacles.clear();
  sc.kp = sc.ki = kGain;
  return sc;
}

RunOptions options(SchemeKind scheme, NoiseKind noise, AvoidanceMode avoidance, double record_interval_s) {
  RunOptions o;
  o.scheme = scheme;
  o.noise = noise;
  o.mode = Mode::discrete;
  o.avoidance = avoidance;
  o.record_interval_s = record_interval_s;
  return o;
}

Vector3<double> unit_vector(SplitMix64& rng) {
  for (;;) {
    const Vector3<double> v(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
    const double n = v.norm();
    if (n > 0.1 && n <= 1) return v / n;
  }
}

// A point of a link of the MVN motion, a direction normal to the link and an offset of 0.01-0.04 m: a
// point there, a 0.2 m segment through it across the offset, or a window whose frame edge passes through it.
Obstacle<double> place(const RunResult& mvn, SplitMix64& rng, int shape, std::string& name) {
  // After the first tenth of the path: an obstacle at the start refuses the damper's run (and is no test).
  const double n = static_cast<double>(mvn.samples.size());
  const Sample& s = mvn.samples[static_cast<std::size_t>((0.1 + 0.9 * rng.uniform()) * n) % mvn.samples.size()];
  const std::size_t links = s.link_ends_m.size() / 2;
  const std::size_t l = static_cast<std::size_t>(rng.uniform() * static_cast<double>(links));
  const Vector3<double> a = s.link_ends_m[2 * l], b = s.link_ends_m[2 * l + 1];
  const Vector3<double> p = a + rng.uniform() * (b - a);
  const Vector3<double> axis = (b - a).norm() > 1e-9 ? Vector3<double>((b - a).normalized()) : Vector3<double>::UnitZ();
  Vector3<double> normal = unit_vector(rng);
  normal = (normal - normal.dot(axis) * axis).normalized();
  const Vector3<double> c = p + (0.01 + 0.03 * rng.uniform()) * normal;
  if (shape == 0) {
    name = "point";
    return Obstacle<double>::point(c);
  }
  if (shape == 1) {
    name = "segment";
    const Vector3<double> along = normal.cross(unit_vector(rng)).normalized();
    return Obstacle<double>::segment(c - 0.1 * along, c + 0.1 * along);
  }
  name = "window";
  const double w = 0.2 + 0.2 * rng.uniform();
  return Obstacle<double>::window_in_plane_z(c.z(), c.x(), c.x() + w, c.y() - w / 2, c.y() + w / 2);
}

StudyRun study_run(const Scenario& sc, SchemeKind scheme, NoiseKind noise, AvoidanceMode avoidance) {
  const RunResult r = run_simulation(sc, options(scheme, noise, avoidance, 0.05));
  StudyRun out;
  out.min_distance_m = r.min_distance_m;
  out.mav_error_m = r.mav_error_m.maxCoeff();
  out.margin_m = avoidance == AvoidanceMode::damper ? r.clearance_margin.margin_m : 0;
  out.infeasible_steps = r.clearance_infeasible_steps;
  out.unsolved_steps = r.clearance_unsolved_steps;
  out.dropped_row_steps = r.clearance_rows_dropped_steps;
  out.failed = r.failed;
  return out;
}

// Candidates for one arm until `per_arm` are kept.
void study_arm(const std::string& arm, int arm_index, int per_arm, ClearanceStudy& study) {
  const Scenario base = base_scene(arm);
  const RunResult free_motion =
      run_simulation(base, options(SchemeKind::mvn, NoiseKind::zero, AvoidanceMode::escape, 0.01));
  int kept = 0;
  for (int i = 0; i < 8 * per_arm && kept < per_arm; ++i) {
    ++study.candidates;
    SplitMix64 rng(study.seed, static_cast<std::uint64_t>(arm_index) * 100000u + static_cast<std::uint64_t>(i));
    StudyPlacement pl;
    pl.arm = arm;
    Scenario sc = base;
    sc.obstacles = {place(free_motion, rng, i % 3, pl.shape)};
    pl.obstacle = sc.obstacles.front();
    cell::CellConfig start = sc;
    start.avoidance = AvoidanceMode::damper;
    start.damper.safe_m = kStartClearance_m;
    start.damper.influence_m = 2 * kStartClearance_m;
    if (start.clearance_refusal()) {
      ++study.start_too_close;
      continue;
    }
    pl.mvn_min_distance_m =
        run_simulation(sc, options(SchemeKind::mvn, NoiseKind::zero, AvoidanceMode::escape, 0.05)).min_distance_m;
    if (pl.mvn_min_distance_m >= study.safety_distance_m) {
      ++study.cleared_by_mvn;
      continue;
    }
    for (std::size_t k = 0; k < kStudyNoises.size(); ++k) {
      pl.escape[k] = study_run(sc, SchemeKind::ntoa, kStudyNoises[k], AvoidanceMode::escape);
      pl.damper[k] = study_run(sc, SchemeKind::ntoa, kStudyNoises[k], AvoidanceMode::damper);
    }
    std::printf("[clearance %s %3d] %-7s MVN d_m %.4f  escape d_m %.4f  damper d_m %.4f (margin %.1e m)\n", arm.c_str(),
                kept + 1, pl.shape.c_str(), pl.mvn_min_distance_m, pl.escape[0].min_distance_m,
                pl.damper[0].min_distance_m, pl.damper[0].margin_m);
    std::fflush(stdout);
    study.kept.push_back(pl);
    ++kept;
  }
}

}  // namespace

ClearanceStudy run_clearance_study(std::uint64_t seed, int per_arm) {
  ClearanceStudy study;
  study.seed = seed;
  study_arm("pa10", 0, per_arm, study);
  study_arm("panda", 1, per_arm, study);
  return study;
}

}  // namespace ntoa::sim
