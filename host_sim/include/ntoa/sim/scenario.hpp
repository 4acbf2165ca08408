// ntoa/sim/scenario.hpp - a simulation scene: robot, initial joints, desired circle, obstacles, escape
// parameters, gains and the noise presets of the paper's section 4. Built-in `point` and `window`, or a
// JSON file (schema in docs/scenarios.md), validated field by field with one-line errors.
#pragma once

#include <string>
#include <vector>

#include "ntoa/control/scheme_params.hpp"
#include "ntoa/sim/circle_path.hpp"
#include "ntoa/sim/noise.hpp"

namespace ntoa::sim {

constexpr int kMaxObstacles = 8;
constexpr double kMaxDurationS = 600.0;  // the longest path a run may follow (memory: simulator.hpp)

struct Scenario {
  std::string name;
  std::string robot = "pa10";  // pa10 | iiwa14
  double tool_length_m = 0.20;  // pa10 only (the iiwa14 model ends at its flange)
  Vector<double, 7> theta0_rad = Vector<double, 7>::Zero();
  CirclePath path;               // start_m = f(theta0) unless the file gives "start_m"
  std::vector<Obstacle<double>> obstacles;
  EscapeProfile<double> escape{0.20, 0.05, 2.0};
  double kappa = 1.0;
  double kp = 10.0;
  double ki = 10.0;
  double safety_distance_m = 0.05;
  double divergence_limit_m = 0.1;  // |e| beyond this ends a run as failed ("error diverged")
  NoiseKind default_noise = NoiseKind::zero;  // the noise a run gets without --noise (the file's noise block)
  NoiseSpec constant_noise;         // presets the --noise option selects
  NoiseSpec time_varying_noise;
  NoiseSpec random_noise;

  RobotModel<double, 7, 4> robot_model() const;
  NoiseSpec noise(NoiseKind kind) const;
};

// The initial joints a scenario of `robot` starts from unless it gives theta0_rad: the paper's for the PA10,
// an elbow-up configuration inside every joint range for the iiwa 14.
Vector<double, 7> default_initial_joints(const std::string& robot);

// Built-in scenes; false for an unknown name.
bool builtin_scenario(const std::string& name, Scenario& out);

// Reads a JSON scenario file. On failure returns false and a one-line message naming the problem.
bool load_scenario_file(const std::string& path, Scenario& out, std::string& error);
// The same from the file's text (`name` labels the messages); the fuzzer's entry point.
bool parse_scenario(const std::string& text, const std::string& name, Scenario& out, std::string& error);

// `point`, `window` or a file path.
bool resolve_scenario(const std::string& name_or_path, Scenario& out, std::string& error);

}  // namespace ntoa::sim
