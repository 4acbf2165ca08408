// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/cell_config.hpp - what a controller in a robot cell is configured with: the robot (and its
// tool), the task (arm.hpp), the configuration it starts from, the desired circle of eq. (6), the obstacles and the scheme's
// gains and escape profile (eq. (7), Lee & Buss). Read from the cell fields of a scenario file (schema in
// docs/scenarios.md), or the paper's built-in `point` and `window`. The simulator's Scenario adds the world's
// fields (noise, safety and divergence limits); a controller reads the same file and ignores those.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ntoa/cell/arm.hpp"
#include "ntoa/cell/obstacle_motion.hpp"
#include "ntoa/cell/refusal.hpp"
#include "ntoa/control/scheme_params.hpp"
#include "ntoa/geometry/obstacle.hpp"
#include "ntoa/kinematics/robot_model.hpp"
#include "ntoa/task/circle_path.hpp"

namespace ntoa::cell {

constexpr int kMaxObstacles = 8;
constexpr double kMaxDurationS = 600.0;            // the longest path a file may ask for
constexpr std::size_t kMaxWaypoints = 64;          // of an obstacle's "motion"
constexpr double kMaxObstacleSpeedMps = 5.0;       // what the controller takes from perception (app::CellPolicy)
constexpr double kMaxObstacleCoordinateM = 100.0;  // a scenario obstacle lies within this of the base, per axis

struct CellConfig {
  std::string name;
  std::string robot = "pa10";                             // kRobotNames (arm.hpp), or the name of robot_block
  std::optional<RobotBlock> robot_block;                  // a robot given in full in the scenario file
  double tool_length_m = 0.20;                            // pa10 only (the other models end at their flange)
  Eigen::VectorXd theta0_rad = Eigen::VectorXd::Zero(7);  // one per joint of the robot
  TaskKind task = TaskKind::position;
  CirclePath path;                               // start_m = f(theta0) unless the file gives "start_m"
  std::optional<Matrix3<double>> path_rotation;  // a pose task's desired tool orientation, if the path gives one
  std::vector<Obstacle<double>> obstacles;       // at t = 0 (a moving one with its velocity then)
  std::vector<ObstacleMotion> motions;           // obstacles[k] moves by motions[k] (none or still: it stays)
  // obstacles[k] is reported by the perception when the cell has one ("perceived", default true); a fixture
  // with "perceived": false is known from the configuration alone and never goes stale.
  std::vector<bool> perceived;
  EscapeProfile<double> escape{0.20, 0.05, 2.0};
  double kappa = 1.0;
  double kp = 10.0;
  double ki = 10.0;
  // The joint-limit term (firmware joint_limits.hpp): off in the paper's scenes, on in a scenario file
  // unless it says "joint_limits": false.
  bool keep_joint_limits = false;
  // The avoidance: the paper's escape (default) or the velocity-damper constraint ("avoidance": "damper",
  // with the "damper" block's xi, influence and safe distances: firmware clearance_constraint.hpp).
  AvoidanceMode avoidance = AvoidanceMode::escape;
  DamperParams<double> damper = default_damper<double>();

  // f(model) with the cell's arm (arm.hpp).
  template <typename F>
  decltype(auto) visit_arm(F&& f) const {
    if (robot_block) return cell::visit_arm(*robot_block, f);
    return cell::visit_arm(robot, tool_length_m, f);
  }
  // Obstacle k at time t, and whether any obstacle moves.
  Obstacle<double> obstacle_at(std::size_t k, double t_s) const {
    return k < motions.size() ? motions[k].at(obstacles[k], t_s) : obstacles[k];
  }
  bool is_perceived(std::size_t k) const { return k >= perceived.size() || perceived[k]; }
  bool has_moving_obstacles() const {
    for (const auto& m : motions) {
      if (m.moves()) return true;
    }
    return false;
  }
  int joints() const {
    return visit_arm([](const auto& m) { return std::decay_t<decltype(m)>::kJoints; });
  }

  // The scheme's parameters as a loop sampled at `rate_hz` runs them: the cell's gains (pole-matched where
  // h kP >= 1: discrete_gains.hpp), kappa, escape profile and joint-limit term.
  SchemeParams<double> loop_params(SchemeKind scheme, double rate_hz) const;

  // A bus run at `rate_hz` needs a period (whole microseconds, as the loop is configured) no shorter than the
  // arm's message table allows within 60 % of the bus (protocol::min_period_us): nullopt when it fits, else a
  // refusal of `option` naming the fastest whole rate whose rounded period fits.
  MaybeRefusal bus_rate_refusal(double rate_hz, const std::string& option) const;
  // nullopt when every perceived obstacle is a shape an OBSTACLE_UPDATE can describe, else a refusal of the
  // first that is not ("obstacles[k]": a window; only a fixture may be one).
  MaybeRefusal unreportable_obstacle_refusal() const;

  // The escape acts in the null space the task leaves: nullopt when there is one (or the escape is off), else
  // a refusal of `task` (a pose task on a 6-joint arm).
  MaybeRefusal null_space_refusal(bool uses_escape) const;

  // nullopt when the start may run, else a refusal: in every mode of a link that starts inside an obstacle
  // (of "obstacles[k]", naming the link); in the damper mode, which keeps d >= d_s from a start with
  // d >= d_s, of a start closer than the safe distance (of damper.safe_m, by how much).
  MaybeRefusal clearance_refusal() const;
};

// The loop period (whole microseconds) of a control rate, as every bus run and ntoa-controller configure it.
inline std::uint32_t loop_period_us(double rate_hz) { return static_cast<std::uint32_t>(std::lround(1e6 / rate_hz)); }

// Whether two cells have the same arm: the same built-in robot (and PA10 tool), or robot blocks described alike.
bool same_arm(const CellConfig& a, const CellConfig& b);

// The fields of a scenario file: the cell's, read here, and the simulation's, which the simulator reads
// and a controller ignores.
inline const std::vector<std::string> kCellFields{"name", "extends", "robot",        "tool_length_m", "theta0_rad",
                                                  "task", "path",    "obstacles",    "escape",        "kappa",
                                                  "kp",   "ki",      "joint_limits", "avoidance",     "damper"};
inline const std::vector<std::string> kSimulationFields{
    "safety_distance_m", "divergence_limit_m", "divergence_limit_rad", "noise", "setpoint_rate_hz", "obstacle_rate_hz"};
std::vector<std::string> scenario_fields();  // both

// The initial joints a cell of `robot` starts from unless it gives theta0_rad: the paper's for the PA10, an
// elbow-up configuration inside every joint range for the iiwa 14, the maker's ready pose for the Panda and
// an elbow-up pose with the tool pointing down for the UR5e.
Eigen::VectorXd default_initial_joints(const std::string& robot);

// The tool's position and orientation at the cell's initial joints: where the path starts and, for a
// pose task without path.orientation_rpy_rad, the orientation it holds.
Vector3<double> initial_tool_position_m(const CellConfig& c);
Matrix3<double> initial_tool_rotation(const CellConfig& c);
// The orientation a pose task holds: the path's ("path": {"orientation_rpy_rad"}), else the initial one.
Matrix3<double> desired_tool_rotation(const CellConfig& c);

// The paper's scenes of section 4 (`point`, `window`); false for another name.
bool paper_cell(const std::string& name, CellConfig& out);

// The defaults of a scenario file without "extends": the paper's robot, joints, circle and escape, no obstacle.
CellConfig default_cell(const std::string& name);

// Reads the cell fields of a scenario object over `c` ("extends" is the caller's: it picks the base), then
// checks the circle against the arm's reach. Throws FieldError (json_fields.hpp) naming the field.
void read_cell_fields(const nlohmann::json& j, CellConfig& c);

// The cell scenes: a point moving at 0.3 m/s into the PA10's and the Panda's tool, a sphere
// crossing the PA10's circle; the planner's setpoints and the perception's updates at 100 Hz over the bus,
// the damper mode. Their scenario JSON (simulation fields included), or nullptr for another name.
inline constexpr std::array<const char*, 4> kCellSceneNames{
    {"pa10_moving_point", "pa10_crossing_sphere", "panda_moving_point", "panda_crossing_sphere"}};
const char* cell_scene_text(const std::string& name);

// `point`, `window`, a cell scene or a scenario file, for a controller: the simulation's fields are
// accepted and unused.
bool resolve_cell(const std::string& name_or_path, CellConfig& out, std::string& error);

}  // namespace ntoa::cell
