// SPDX-License-Identifier: Apache-2.0
// cell_config.cpp - the cell read from a scenario file's cell fields (each error names its field) or built in (the
// paper's point and window, the cell scenes), its gains for the sampled loop, and its refusals (cell_config.hpp).
#include "ntoa/cell/cell_config.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "ntoa/cell/json_fields.hpp"
#include "ntoa/control/discrete_gains.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/app/cell_inputs.hpp"
#include "ntoa/avoidance/critical_points.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/task/paper_scenes.hpp"

namespace ntoa::cell {

SchemeParams<double> CellConfig::loop_params(SchemeKind scheme, double rate_hz) const {
  SchemeParams<double> params = SchemeParams<double>::of_kind(scheme, kp, ki, kappa, escape);
  params.keep_joint_limits = keep_joint_limits;
  params.avoidance = avoidance;
  params.damper = damper;
  map_gains_to_sampled_loop(params.kp, params.ki, 1.0 / rate_hz);
  map_gains_to_sampled_loop(params.kp_rotation, params.ki_rotation, 1.0 / rate_hz);  // a pose task's rows
  return params;
}

MaybeRefusal CellConfig::unreportable_obstacle_refusal() const {
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if (is_perceived(k) && obstacles[k].kind == ObstacleKind::window) {
      return Refusal{"obstacles[" + std::to_string(k) + "]",
                     "a window cannot be reported over the bus (point, segment, sphere, capsule); "
                     "\"perceived\": false makes it a fixture"};
    }
  }
  return std::nullopt;
}

MaybeRefusal CellConfig::bus_rate_refusal(double rate_hz, const std::string& option) const {
  const std::uint32_t min_us = visit_arm([](const auto& m) {
    constexpr std::uint32_t kMinUs = protocol::min_period_us<std::decay_t<decltype(m)>::kJoints>(protocol::BusTiming{});
    return kMinUs;
  });
  if (loop_period_us(rate_hz) >= min_us) return std::nullopt;
  std::ostringstream out;
  out << rate_hz << " Hz is faster than the " << joints() << "-joint arm's message table allows within 60 % of the bus "
      << "(a period of at least " << min_us << " us: at most " << static_cast<long>(1e6 / (min_us - 0.5)) << " Hz)";
  return Refusal{option, out.str()};
}

MaybeRefusal CellConfig::null_space_refusal(bool uses_escape) const {
  if (!uses_escape || joints() > task_dimension(task)) return std::nullopt;
  return Refusal{"task", "a pose task on the " + robot + " (" + std::to_string(joints()) +
                             " joints) leaves no null space for the escape; use kappa 0 (the scenario's \"kappa\", or "
                             "ntoa-sim's --kappa) or the scheme mvn, or the position task"};
}

MaybeRefusal CellConfig::clearance_refusal() const {
  if (obstacles.empty()) return std::nullopt;
  struct Nearest {
    double distance_m;
    int link, obstacle;
  };
  const Nearest n = visit_arm([&](const auto& model) {
    using Model = std::decay_t<decltype(model)>;
    ChainPose<double, Model::kJoints, Model::kFeatures> pose;
    forward_kinematics(model, Vector<double, Model::kJoints>(theta0_rad), pose);
    ObstacleSet<double, kMaxObstacles> set;
    for (const auto& o : obstacles) set.add(o);
    CriticalPointSet<double, Model::kLinks, kMaxObstacles> points;
    find_critical_points(model, pose, set, points);
    if (points.nearest < 0) return Nearest{points.min_distance_m(), -1, -1};
    const auto& cp = points.points[static_cast<std::size_t>(points.nearest)];
    return Nearest{cp.distance_m, cp.link, cp.obstacle};
  });
  char buf[240];
  // In every mode: an arm that starts inside an obstacle has collided before the run begins.
  if (n.link >= 0 && n.distance_m <= 0) {
    std::snprintf(buf, sizeof buf, "link %d starts inside it (d = %.6g m at theta0_rad)", n.link + 1, n.distance_m);
    return Refusal{"obstacles[" + std::to_string(n.obstacle) + "]", buf};
  }
  if (avoidance != AvoidanceMode::damper || n.distance_m >= damper.safe_m) return std::nullopt;
  std::snprintf(buf, sizeof buf,
                "the start configuration is %.6g m closer than the safe distance %.6g m (d = %.6g m at theta0_rad)",
                damper.safe_m - n.distance_m, damper.safe_m, n.distance_m);
  return Refusal{"damper.safe_m", buf};
}

bool same_arm(const CellConfig& a, const CellConfig& b) {
  if (a.robot_block || b.robot_block)
    return a.robot_block && b.robot_block && a.robot_block->description == b.robot_block->description;
  return a.robot == b.robot && (a.robot != "pa10" || a.tool_length_m == b.tool_length_m);
}

Eigen::VectorXd default_initial_joints(const std::string& robot) {
  constexpr double kPi = detail::kPi;
  Eigen::VectorXd q(7);
  if (robot == "iiwa14") {
    q << 0.0, 0.7, 0.0, -1.0, 0.0, 1.4, 0.0;
  } else if (robot == "panda") {
    q << 0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4;
  } else if (robot == "ur5e") {
    q.resize(6);
    q << 0.0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0.0;
  } else {
    q = paper_initial_joints();
  }
  return q;
}

namespace {

// The initial tool pose, from the arm's forward kinematics.
template <typename F>
auto with_initial_pose(const CellConfig& c, F&& f) {
  return c.visit_arm([&](const auto& model) {
    using Model = std::decay_t<decltype(model)>;
    ChainPose<double, Model::kJoints> pose;
    forward_kinematics(model, Vector<double, Model::kJoints>(c.theta0_rad), pose);
    return f(model, pose);
  });
}

}  // namespace

Vector3<double> initial_tool_position_m(const CellConfig& c) {
  return with_initial_pose(c, [](const auto&, const auto& pose) { return Vector3<double>(pose.end_effector_m()); });
}

Matrix3<double> initial_tool_rotation(const CellConfig& c) {
  return with_initial_pose(c,
                           [](const auto&, const auto& pose) { return Matrix3<double>(pose.end_effector_rotation()); });
}

Matrix3<double> desired_tool_rotation(const CellConfig& c) {
  return c.path_rotation.value_or(initial_tool_rotation(c));
}

namespace {

void start_path_at_initial_tip(CellConfig& c) { c.path.start_m = initial_tool_position_m(c); }

double radius(const json& j, const std::string& where) {
  const double r = number(field(j, "radius_m", where), where + ".radius_m");
  if (!(r > 0) || r > app::kMaxObstacleRadius) throw FieldError(where + ".radius_m: must be in (0, 2] m");
  return r;
}

Obstacle<double> obstacle(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) {
    throw FieldError(where + ": expected an object with a \"type\"");
  }
  const std::string type = j["type"];
  if (type == "point") {
    only_keys(j, where, {"type", "position_m", "motion", "perceived"});
    return Obstacle<double>::point(vec_field<3>(j, "position_m", where));
  }
  if (type == "sphere") {
    only_keys(j, where, {"type", "position_m", "radius_m", "motion", "perceived"});
    return Obstacle<double>::sphere(vec_field<3>(j, "position_m", where), radius(j, where));
  }
  if (type == "segment") {
    only_keys(j, where, {"type", "a_m", "b_m", "motion", "perceived"});
    return Obstacle<double>::segment(vec_field<3>(j, "a_m", where), vec_field<3>(j, "b_m", where));
  }
  if (type == "capsule") {
    only_keys(j, where, {"type", "a_m", "b_m", "radius_m", "motion", "perceived"});
    return Obstacle<double>::capsule(vec_field<3>(j, "a_m", where), vec_field<3>(j, "b_m", where), radius(j, where));
  }
  if (type == "window") {
    only_keys(j, where, {"type", "corners_m", "motion", "perceived"});
    const json& c = field(j, "corners_m", where);
    if (!c.is_array() || c.size() != 4) throw FieldError(where + ".corners_m: expected 4 corners");
    return Obstacle<double>::window(vec<3>(c[0], where + ".corners_m[0]"), vec<3>(c[1], where + ".corners_m[1]"),
                                    vec<3>(c[2], where + ".corners_m[2]"), vec<3>(c[3], where + ".corners_m[3]"));
  }
  if (type == "window_z") {
    only_keys(j, where, {"type", "z_m", "x_m", "y_m", "motion", "perceived"});
    const auto x = vec_field<2>(j, "x_m", where);
    const auto y = vec_field<2>(j, "y_m", where);
    if (!(x(0) < x(1)) || !(y(0) < y(1))) throw FieldError(where + ": x_m and y_m must be [min, max] with min < max");
    return Obstacle<double>::window_in_plane_z(number(field(j, "z_m", where), where + ".z_m"), x(0), x(1), y(0), y(1));
  }
  throw FieldError(where + ".type: unknown obstacle type '" + type +
                   "' (point, sphere, segment, capsule, window, window_z)");
}

// Every coordinate of a shape within kMaxObstacleCoordinateM of the base: any distance to the arm is then finite
// (a shape at 1e200 m has no finite distance: its squares overflow) and fits every scalar of the controller.
void check_reach(const Obstacle<double>& shape, const std::string& where) {
  for (int e = 0; e < shape.edge_count; ++e) {
    const Segment<double>& edge = shape.edges[static_cast<std::size_t>(e)];
    if (edge.a_m.cwiseAbs().maxCoeff() > kMaxObstacleCoordinateM ||
        edge.b_m.cwiseAbs().maxCoeff() > kMaxObstacleCoordinateM) {
      throw FieldError(where + ": a coordinate beyond " + std::to_string(static_cast<int>(kMaxObstacleCoordinateM)) +
                       " m of the base (the limit of a scenario's obstacles)");
    }
  }
}

// A speed the controller takes from perception (app::CellPolicy::max_obstacle_speed_mps's default).
void check_speed(const Vector3<double>& v, const std::string& where) {
  if (v.norm() > kMaxObstacleSpeedMps) throw FieldError(where + ": faster than 5 m/s");
}

ObstacleMotion motion(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw FieldError(where + ": expected an object with a \"type\"");
  ObstacleMotion m;
  const std::string type = j["type"];
  if (type == "linear") {
    only_keys(j, where, {"type", "velocity_mps"});
    m.kind = ObstacleMotion::Kind::linear;
    m.velocity_mps = vec_field<3>(j, "velocity_mps", where);
    check_speed(m.velocity_mps, where + ".velocity_mps");
    return m;
  }
  if (type != "waypoints")
    throw FieldError(where + ".type: unknown motion '" + one_line(type) + "' (linear, waypoints)");
  only_keys(j, where, {"type", "points"});
  const json& points = field(j, "points", where);
  if (!points.is_array() || points.empty() || points.size() > kMaxWaypoints) {
    throw FieldError(where + ".points: expected 1 to " + std::to_string(kMaxWaypoints) + " points [t, x, y, z]");
  }
  m.kind = ObstacleMotion::Kind::waypoints;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = where + ".points[" + std::to_string(i) + "]";
    const Vector<double, 4> w = vec<4>(points[i], at);
    if (w(0) < 0 || (i > 0 && !(w(0) > m.points.back()[0])))
      throw FieldError(at + ": times must be >= 0 and increasing");
    if (i > 0) {
      const auto& a = m.points.back();
      check_speed((w.tail<3>() - Vector3<double>(a[1], a[2], a[3])) / (w(0) - a[0]), at);
    }
    m.points.push_back({w(0), w(1), w(2), w(3)});
  }
  return m;
}

// The circle must stay inside the arm's reach sphere around the shoulder (frame 1): the lengths of the
// later DH rows (and of the tool offset).
void check_workspace(const CellConfig& c) {
  const auto [shoulder, reach] = with_initial_pose(c, [](const auto& model, const auto& pose) {
    using Model = std::decay_t<decltype(model)>;
    double length = model.tool.position_m.norm();
    for (int i = 1; i < Model::kJoints; ++i) {
      const auto& dh = model.dh[static_cast<std::size_t>(i)];
      length += std::hypot(dh.a_m, dh.d_m);
    }
    return std::pair<Vector3<double>, double>(pose.origin_m[1], length);
  });
  for (int k = 0; k <= 200; ++k) {
    const Vector3<double> p = c.path.position_m(c.path.duration_s * k / 200.0);
    if ((p - shoulder).norm() > reach) {
      std::ostringstream msg;
      msg << "path: point (" << p.transpose() << ") m is outside the workspace (reach " << reach
          << " m from the shoulder)";
      throw FieldError(msg.str());
    }
  }
}

Eigen::VectorXd joint_vector(const json& j, int joints, const std::string& field) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(joints)) {
    throw FieldError(field + ": expected " + std::to_string(joints) + " numbers (one per joint of the robot)");
  }
  Eigen::VectorXd v(joints);
  for (int i = 0; i < joints; ++i) v(i) = number(j[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
  return v;
}

// Each joint at 0 where its range holds 0, else at the middle of its range.
Eigen::VectorXd block_initial_joints(const RobotBlock& b) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(b.joints.size()));
  for (std::size_t i = 0; i < b.joints.size(); ++i) {
    const JointSpec& s = b.joints[i];
    q(static_cast<Eigen::Index>(i)) = s.min_rad <= 0.0 && 0.0 <= s.max_rad ? 0.0 : 0.5 * (s.min_rad + s.max_rad);
  }
  return q;
}

void read_robot_choice(const json& r, CellConfig& c) {
  if (r.is_object()) {
    c.robot_block = read_robot_block(r);
    c.robot = c.robot_block->name;
    c.theta0_rad = block_initial_joints(*c.robot_block);
    return;
  }
  if (!r.is_string() || !is_robot_name(r.get<std::string>())) {
    throw FieldError("robot: expected \"pa10\", \"iiwa14\", \"panda\", \"ur5e\" or a robot object (docs/scenarios.md)");
  }
  if (c.robot_block || c.robot != r) c.theta0_rad = default_initial_joints(r);  // defaults follow the robot
  c.robot_block.reset();
  c.robot = r;
}

void read_robot(const json& j, CellConfig& c) {
  if (j.contains("robot")) read_robot_choice(j["robot"], c);
  if (j.contains("tool_length_m")) {
    if (c.robot_block) throw FieldError("tool_length_m: applies to the pa10 only (a robot object gives its \"tool\")");
    if (c.robot != "pa10")
      throw FieldError("tool_length_m: applies to the pa10 only (the " + c.robot + " model ends at its flange)");
    c.tool_length_m = non_negative(j["tool_length_m"], "tool_length_m");
  }
  if (j.contains("theta0_rad")) c.theta0_rad = joint_vector(j["theta0_rad"], c.joints(), "theta0_rad");
  const MaybeRefusal outside = c.visit_arm([&](const auto& model) -> MaybeRefusal {
    for (int i = 0; i < std::decay_t<decltype(model)>::kJoints; ++i) {
      const double q = c.theta0_rad(i), lo = model.joint_min_rad(i), hi = model.joint_max_rad(i);
      if (q >= lo && q <= hi) continue;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.6g rad is outside joint %d's limits [%.6g, %.6g] rad", q, i + 1, lo, hi);
      return Refusal{"theta0_rad[" + std::to_string(i) + "]", buf};
    }
    return std::nullopt;
  });
  if (outside) throw FieldError(outside->message());
  start_path_at_initial_tip(c);
}

void read_task(const json& j, CellConfig& c) {
  if (!j.contains("task")) return;
  if (!j["task"].is_string() || !enum_from_name(j["task"].get<std::string>().c_str(), kTaskNames, c.task)) {
    throw FieldError("task: expected \"position\" or \"pose\"");
  }
}

void read_path(const json& p, CellConfig& c) {
  CirclePath& path = c.path;
  only_keys(p, "path", {"radius_m", "duration_s", "tilt_rad", "turns", "start_m", "orientation_rpy_rad"});
  if (p.contains("orientation_rpy_rad"))
    c.path_rotation = rpy_rotation(p["orientation_rpy_rad"], "path.orientation_rpy_rad");
  if (p.contains("turns")) path.turns = positive(p["turns"], "path.turns");
  if (p.contains("radius_m")) path.radius_m = positive(p["radius_m"], "path.radius_m");
  if (p.contains("duration_s")) path.duration_s = positive(p["duration_s"], "path.duration_s");
  if (path.duration_s > kMaxDurationS) {
    throw FieldError("path.duration_s: must be at most " + std::to_string(static_cast<int>(kMaxDurationS)) + " s");
  }
  if (p.contains("tilt_rad")) path.tilt_rad = number(p["tilt_rad"], "path.tilt_rad");
  if (p.contains("start_m")) path.start_m = vec<3>(p["start_m"], "path.start_m");
}

void read_obstacles(const json& list, CellConfig& c) {
  if (!list.is_array()) throw FieldError("obstacles: expected an array");
  if (list.size() > static_cast<std::size_t>(kMaxObstacles)) {
    throw FieldError("obstacles: at most " + std::to_string(kMaxObstacles) + " obstacles");
  }
  c.obstacles.clear();
  c.motions.clear();
  c.perceived.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    const Obstacle<double> shape = obstacle(list[i], where);
    check_reach(shape, where);
    c.motions.push_back(list[i].contains("motion") ? motion(list[i]["motion"], where + ".motion") : ObstacleMotion{});
    c.obstacles.push_back(c.motions.back().at(shape, 0.0));  // where it is, and how fast, at t = 0
    c.perceived.push_back(!list[i].contains("perceived") || boolean(list[i]["perceived"], where + ".perceived"));
    if (!c.perceived.back() && c.motions.back().moves()) {
      throw FieldError(where +
                       ".perceived: a moving obstacle is known only from the perception (false is for a fixture)");
    }
  }
}

void read_escape(const json& e, EscapeProfile<double>& escape) {
  only_keys(e, "escape", {"d1_m", "d2_m", "v0_mps"});
  if (e.contains("d1_m")) escape.outer_m = positive(e["d1_m"], "escape.d1_m");
  if (e.contains("d2_m")) escape.inner_m = non_negative(e["d2_m"], "escape.d2_m");
  if (e.contains("v0_mps")) escape.max_speed_mps = non_negative(e["v0_mps"], "escape.v0_mps");
  if (!escape.is_valid()) throw FieldError("escape: d1_m must be greater than d2_m");
}

void read_damper(const json& e, DamperParams<double>& damper) {
  only_keys(e, "damper", {"xi", "influence_m", "safe_m"});
  if (e.contains("xi")) damper.gain_xi = positive(e["xi"], "damper.xi");
  if (e.contains("influence_m")) damper.influence_m = positive(e["influence_m"], "damper.influence_m");
  if (e.contains("safe_m")) damper.safe_m = non_negative(e["safe_m"], "damper.safe_m");
  if (!(damper.influence_m > damper.safe_m)) throw FieldError("damper.influence_m: must be greater than damper.safe_m");
}

void read_avoidance(const json& j, CellConfig& c) {
  if (j.contains("avoidance")) {
    const json& a = j["avoidance"];
    if (!a.is_string() || !enum_from_name(a.get<std::string>().c_str(), kAvoidanceModeNames, c.avoidance)) {
      throw FieldError("avoidance: expected \"escape\" or \"damper\"");
    }
  }
  if (j.contains("damper")) read_damper(j["damper"], c.damper);
}

}  // namespace

std::vector<std::string> scenario_fields() {
  std::vector<std::string> all = kCellFields;
  all.insert(all.end(), kSimulationFields.begin(), kSimulationFields.end());
  return all;
}

bool paper_cell(const std::string& name, CellConfig& out) {
  if (name != "point" && name != "window") return false;
  CellConfig c;
  c.name = name;
  c.theta0_rad = paper_initial_joints();
  c.escape = paper_escape_profile();
  c.kappa = kPaperKappa;
  c.obstacles.push_back(name == "point" ? paper_point_obstacle() : paper_window_obstacle());
  start_path_at_initial_tip(c);
  out = c;
  return true;
}

CellConfig default_cell(const std::string& name) {
  CellConfig c;
  paper_cell("point", c);
  c.obstacles.clear();
  c.name = name;
  return c;
}

void read_cell_fields(const json& j, CellConfig& c) {
  c.keep_joint_limits = true;  // a scenario file is a user's cell, not the paper's experiment
  if (j.contains("joint_limits")) c.keep_joint_limits = boolean(j["joint_limits"], "joint_limits");
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw FieldError("name: expected a string");
    c.name = j["name"];
  }
  read_robot(j, c);
  read_task(j, c);
  if (j.contains("path")) read_path(j["path"], c);
  if (c.path_rotation && c.task != TaskKind::pose) {
    throw FieldError("path.orientation_rpy_rad: applies to the pose task (\"task\": \"pose\")");
  }
  if (j.contains("obstacles")) read_obstacles(j["obstacles"], c);
  if (j.contains("escape")) read_escape(j["escape"], c.escape);
  if (j.contains("kappa")) c.kappa = non_negative(j["kappa"], "kappa");
  if (j.contains("kp")) c.kp = non_negative(j["kp"], "kp");
  if (j.contains("ki")) c.ki = non_negative(j["ki"], "ki");
  read_avoidance(j, c);
  check_workspace(c);
  if (const MaybeRefusal refusal = c.clearance_refusal()) throw FieldError(refusal->message());
}

namespace {

// The cell scenes, in the order of kCellSceneNames: obstacles that move, told by the perception
// and the path by the planner, both at 100 Hz over the bus; the damper mode. The point crosses 0.3 m over
// 1 s into the tool's path; the sphere (r 0.03 m) crosses the circle at 0.1 m/s, its centre on the desired
// tool position at 2.5 s (a quarter of the circle), having come 0.25 m along (0, -1/2, sqrt(3)/2).
const char* const kCellScenes[] = {
    R"({"name": "pa10_moving_point", "extends": "point", "avoidance": "damper",
        "obstacles": [{"type": "point", "position_m": [0.0212132, -0.25, 1.2446093],
                       "motion": {"type": "waypoints", "points": [[0, 0.0212132, -0.25, 1.2446093], [1, 0.0212132, 0.05, 1.2446093]]}}],
        "setpoint_rate_hz": 100, "obstacle_rate_hz": 100})",
    R"({"name": "pa10_crossing_sphere", "extends": "point", "avoidance": "damper",
        "obstacles": [{"type": "sphere", "position_m": [-0.057647, 0.262818, 1.107672], "radius_m": 0.03,
                       "motion": {"type": "linear", "velocity_mps": [0, -0.05, 0.0866025]}}],
        "divergence_limit_m": 0.5, "setpoint_rate_hz": 100, "obstacle_rate_hz": 100})",
    R"({"name": "panda_moving_point", "robot": "panda", "path": {"radius_m": 0.1}, "avoidance": "damper",
        "obstacles": [{"type": "point", "position_m": [0.3068906, -0.25, 0.5902821],
                       "motion": {"type": "waypoints", "points": [[0, 0.3068906, -0.25, 0.5902821], [1, 0.3068906, 0.05, 0.5902821]]}}],
        "setpoint_rate_hz": 100, "obstacle_rate_hz": 100})",
    R"({"name": "panda_crossing_sphere", "robot": "panda", "path": {"radius_m": 0.1}, "avoidance": "damper",
        "obstacles": [{"type": "sphere", "position_m": [0.2674606, 0.1939091, 0.4135667], "radius_m": 0.03,
                       "motion": {"type": "linear", "velocity_mps": [0, -0.05, 0.0866025]}}],
        "divergence_limit_m": 0.5, "setpoint_rate_hz": 100, "obstacle_rate_hz": 100})"};
static_assert(sizeof kCellScenes / sizeof kCellScenes[0] == kCellSceneNames.size(), "a text for every cell scene name");

}  // namespace

const char* cell_scene_text(const std::string& name) {
  for (std::size_t i = 0; i < kCellSceneNames.size(); ++i) {
    if (name == kCellSceneNames[i]) return kCellScenes[i];
  }
  return nullptr;
}

bool resolve_cell(const std::string& name_or_path, CellConfig& out, std::string& error) {
  if (paper_cell(name_or_path, out)) return true;
  std::string text;
  if (const char* scene = cell_scene_text(name_or_path); scene != nullptr) {
    text = scene;
  } else if (!read_text_file(name_or_path, text, error)) {
    return false;
  }
  CellConfig c = default_cell(name_or_path);
  const auto read = [&c](const json& j) {
    only_keys(j, "scenario", scenario_fields());
    if (j.contains("extends") && (!j["extends"].is_string() || !paper_cell(j["extends"].get<std::string>(), c))) {
      throw FieldError("extends: expected \"point\" or \"window\"");
    }
    read_cell_fields(j, c);
  };
  if (!parse_json_text(text, name_or_path, read, error)) return false;
  out = c;
  return true;
}

}  // namespace ntoa::cell
