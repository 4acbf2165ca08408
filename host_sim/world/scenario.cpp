#include "ntoa/sim/scenario.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/kinematics/iiwa14.hpp"
#include "ntoa/kinematics/pa10.hpp"
#include "ntoa/sim/paper_scenarios.hpp"

namespace ntoa::sim {

RobotModel<double, 7, 4> Scenario::robot_model() const {
  return robot == "iiwa14" ? iiwa14_model<double>() : pa10_model<double>(tool_length_m);
}

NoiseSpec Scenario::noise(NoiseKind kind) const {
  switch (kind) {
    case NoiseKind::zero: return NoiseSpec{};
    case NoiseKind::constant: return constant_noise;
    case NoiseKind::time_varying: return time_varying_noise;
    case NoiseKind::random: return random_noise;
  }
  return NoiseSpec{};
}

Vector<double, 7> default_initial_joints(const std::string& robot) {
  if (robot == "iiwa14") return (Vector<double, 7>() << 0.0, 0.7, 0.0, -1.0, 0.0, 1.4, 0.0).finished();
  return paper_initial_joints();
}

namespace {

void start_path_at_initial_tip(Scenario& s) {
  ChainPose<double, 7> pose;
  forward_kinematics(s.robot_model(), s.theta0_rad, pose);
  s.path.start_m = pose.end_effector_m();
}

// The paper's scenes, with the noises of sec. 4.1 (point) and 4.2 (window).
Scenario paper_scene(const std::string& name) {
  Scenario s;
  s.name = name;
  s.theta0_rad = paper_initial_joints();
  s.escape = paper_escape_profile();
  s.kappa = kPaperKappa;
  s.safety_distance_m = kSafetyDistance_m;
  s.constant_noise.kind = NoiseKind::constant;
  s.time_varying_noise.kind = NoiseKind::time_varying;
  s.random_noise.kind = NoiseKind::random;
  if (name == "point") {
    s.obstacles.push_back(paper_point_obstacle());
    s.constant_noise.constant_mps = Vector3<double>(0.10, 0.15, 0.20);
  } else {
    s.obstacles.push_back(paper_window_obstacle());
    s.constant_noise.constant_mps = Vector3<double>(0.1, 0.2, 0.3);
    s.time_varying_noise.cosine = true;
  }
  start_path_at_initial_tip(s);
  return s;
}

using nlohmann::json;

// Field readers: each throws a std::runtime_error whose text names the field; load_scenario_file turns it
// into the one-line error (exceptions stay in the host simulator, never in firmware/).
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void only_keys(const json& j, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) throw FieldError(where + ": expected an object");
  const std::set<std::string> keys(allowed.begin(), allowed.end());
  for (const auto& item : j.items()) {
    if (!keys.count(item.key())) throw FieldError(where + ": unknown field '" + item.key() + "'");
  }
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) throw FieldError(where + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw FieldError(where + ": must be finite");
  return v;
}

double positive(const json& j, const std::string& where) {
  const double v = number(j, where);
  if (!(v > 0)) throw FieldError(where + ": must be > 0");
  return v;
}

double non_negative(const json& j, const std::string& where) {
  const double v = number(j, where);
  if (v < 0) throw FieldError(where + ": must be >= 0");
  return v;
}

template <int N>
Vector<double, N> vec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) {
    throw FieldError(where + ": expected an array of " + std::to_string(N) + " numbers");
  }
  Vector<double, N> v;
  for (int i = 0; i < N; ++i) v(i) = number(j[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]");
  return v;
}

Obstacle<double> obstacle(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) {
    throw FieldError(where + ": expected an object with a \"type\"");
  }
  const std::string type = j["type"];
  if (type == "point") {
    only_keys(j, where, {"type", "position_m"});
    return Obstacle<double>::point(vec<3>(j.at("position_m"), where + ".position_m"));
  }
  if (type == "segment") {
    only_keys(j, where, {"type", "a_m", "b_m"});
    return Obstacle<double>::segment(vec<3>(j.at("a_m"), where + ".a_m"), vec<3>(j.at("b_m"), where + ".b_m"));
  }
  if (type == "window") {
    only_keys(j, where, {"type", "corners_m"});
    const json& c = j.at("corners_m");
    if (!c.is_array() || c.size() != 4) throw FieldError(where + ".corners_m: expected 4 corners");
    return Obstacle<double>::window(vec<3>(c[0], where + ".corners_m[0]"), vec<3>(c[1], where + ".corners_m[1]"),
                                    vec<3>(c[2], where + ".corners_m[2]"), vec<3>(c[3], where + ".corners_m[3]"));
  }
  if (type == "window_z") {
    only_keys(j, where, {"type", "z_m", "x_m", "y_m"});
    const auto x = vec<2>(j.at("x_m"), where + ".x_m");
    const auto y = vec<2>(j.at("y_m"), where + ".y_m");
    if (!(x(0) < x(1)) || !(y(0) < y(1))) throw FieldError(where + ": x_m and y_m must be [min, max] with min < max");
    return Obstacle<double>::window_in_plane_z(number(j.at("z_m"), where + ".z_m"), x(0), x(1), y(0), y(1));
  }
  throw FieldError(where + ".type: unknown obstacle type '" + type + "' (point, segment, window, window_z)");
}

// The noise block describes the noises; the one a run gets by default is its "kind", or the only noise
// it describes. --noise overrides.
void read_noise_kind(const json& j, Scenario& s) {
  if (j.contains("kind")) {
    if (!j["kind"].is_string() || !parse_noise_kind(j["kind"].get<std::string>(), s.default_noise)) {
      throw FieldError("noise.kind: expected \"zero\", \"constant\", \"time-varying\" or \"random\"");
    }
    return;
  }
  const int described = static_cast<int>(j.contains("constant_mps")) + static_cast<int>(j.contains("time_varying")) +
                        static_cast<int>(j.contains("random"));
  if (described > 1) throw FieldError("noise: describes several noises; say which applies with \"kind\"");
  if (j.contains("constant_mps")) s.default_noise = NoiseKind::constant;
  if (j.contains("time_varying")) s.default_noise = NoiseKind::time_varying;
  if (j.contains("random")) s.default_noise = NoiseKind::random;
}

void read_noise(const json& j, Scenario& s) {
  only_keys(j, "noise", {"kind", "constant_mps", "time_varying", "random"});
  read_noise_kind(j, s);
  if (j.contains("constant_mps")) s.constant_noise.constant_mps = vec<3>(j["constant_mps"], "noise.constant_mps");
  if (j.contains("time_varying")) {
    const json& t = j["time_varying"];
    only_keys(t, "noise.time_varying", {"amplitude_mps", "frequency_radps", "function"});
    if (t.contains("amplitude_mps")) s.time_varying_noise.amplitude_mps = vec<3>(t["amplitude_mps"], "noise.time_varying.amplitude_mps");
    if (t.contains("frequency_radps")) s.time_varying_noise.frequency_radps = vec<3>(t["frequency_radps"], "noise.time_varying.frequency_radps");
    if (t.contains("function")) {
      const json& f = t["function"];
      if (!f.is_string() || (f != "sin" && f != "cos")) throw FieldError("noise.time_varying.function: expected \"sin\" or \"cos\"");
      s.time_varying_noise.cosine = f == "cos";
    }
  }
  if (j.contains("random")) {
    const json& r = j["random"];
    only_keys(r, "noise.random", {"bound_mps", "hold_s", "seed"});
    if (r.contains("bound_mps")) s.random_noise.random_bound_mps = non_negative(r["bound_mps"], "noise.random.bound_mps");
    if (r.contains("hold_s")) s.random_noise.random_hold_s = positive(r["hold_s"], "noise.random.hold_s");
    if (r.contains("seed")) {
      if (!r["seed"].is_number_unsigned()) throw FieldError("noise.random.seed: expected a non-negative integer");
      s.random_noise.seed = r["seed"].get<std::uint64_t>();
    }
  }
}

// The circle must stay inside the arm's reach sphere around the shoulder (frame 1).
void check_workspace(const Scenario& s) {
  const auto model = s.robot_model();
  ChainPose<double, 7> pose;
  forward_kinematics(model, s.theta0_rad, pose);
  double reach = 0;
  for (int i = 1; i < 7; ++i) {
    const auto& dh = model.dh[static_cast<std::size_t>(i)];
    reach += std::hypot(dh.a_m, dh.d_m);
  }
  for (int k = 0; k <= 200; ++k) {
    const Vector3<double> p = s.path.position_m(s.path.duration_s * k / 200.0);
    if ((p - pose.origin_m[1]).norm() > reach) {
      std::ostringstream msg;
      msg << "path: point (" << p.transpose() << ") m is outside the workspace (reach " << reach << " m from the shoulder)";
      throw FieldError(msg.str());
    }
  }
}

void read_scenario(const json& j, Scenario& s) {
  only_keys(j, "scenario", {"name", "extends", "robot", "tool_length_m", "theta0_rad", "path", "obstacles", "escape",
                            "kappa", "kp", "ki", "safety_distance_m", "divergence_limit_m", "noise"});
  if (j.contains("extends")) {
    if (!j["extends"].is_string() || !builtin_scenario(j["extends"].get<std::string>(), s)) {
      throw FieldError("extends: expected \"point\" or \"window\"");
    }
  }
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw FieldError("name: expected a string");
    s.name = j["name"];
  }
  if (j.contains("robot")) {
    if (!j["robot"].is_string() || (j["robot"] != "pa10" && j["robot"] != "iiwa14")) {
      throw FieldError("robot: expected \"pa10\" or \"iiwa14\"");
    }
    if (s.robot != j["robot"]) s.theta0_rad = default_initial_joints(j["robot"]);  // defaults follow the robot
    s.robot = j["robot"];
  }
  if (j.contains("tool_length_m")) {
    if (s.robot != "pa10") throw FieldError("tool_length_m: applies to the pa10 only (the " + s.robot + " model ends at its flange)");
    s.tool_length_m = non_negative(j["tool_length_m"], "tool_length_m");
  }
  if (j.contains("theta0_rad")) s.theta0_rad = vec<7>(j["theta0_rad"], "theta0_rad");
  if (!s.robot_model().within_joint_limits(s.theta0_rad)) throw FieldError("theta0_rad: outside the robot's joint limits");
  start_path_at_initial_tip(s);
  if (j.contains("path")) {
    const json& p = j["path"];
    only_keys(p, "path", {"radius_m", "duration_s", "tilt_rad", "turns", "start_m"});
    if (p.contains("turns")) s.path.turns = positive(p["turns"], "path.turns");
    if (p.contains("radius_m")) s.path.radius_m = positive(p["radius_m"], "path.radius_m");
    if (p.contains("duration_s")) s.path.duration_s = positive(p["duration_s"], "path.duration_s");
    if (s.path.duration_s > kMaxDurationS) {
      throw FieldError("path.duration_s: must be at most " + std::to_string(static_cast<int>(kMaxDurationS)) + " s");
    }
    if (p.contains("tilt_rad")) s.path.tilt_rad = number(p["tilt_rad"], "path.tilt_rad");
    if (p.contains("start_m")) s.path.start_m = vec<3>(p["start_m"], "path.start_m");
  }
  if (j.contains("obstacles")) {
    const json& list = j["obstacles"];
    if (!list.is_array()) throw FieldError("obstacles: expected an array");
    if (list.size() > static_cast<std::size_t>(kMaxObstacles)) {
      throw FieldError("obstacles: at most " + std::to_string(kMaxObstacles) + " obstacles");
    }
    s.obstacles.clear();
    for (std::size_t i = 0; i < list.size(); ++i) s.obstacles.push_back(obstacle(list[i], "obstacles[" + std::to_string(i) + "]"));
  }
  if (j.contains("escape")) {
    const json& e = j["escape"];
    only_keys(e, "escape", {"d1_m", "d2_m", "v0_mps"});
    if (e.contains("d1_m")) s.escape.outer_m = positive(e["d1_m"], "escape.d1_m");
    if (e.contains("d2_m")) s.escape.inner_m = non_negative(e["d2_m"], "escape.d2_m");
    if (e.contains("v0_mps")) s.escape.max_speed_mps = non_negative(e["v0_mps"], "escape.v0_mps");
    if (!s.escape.is_valid()) throw FieldError("escape: d1_m must be greater than d2_m");
  }
  if (j.contains("kappa")) s.kappa = non_negative(j["kappa"], "kappa");
  if (j.contains("kp")) s.kp = non_negative(j["kp"], "kp");
  if (j.contains("ki")) s.ki = non_negative(j["ki"], "ki");
  if (j.contains("safety_distance_m")) s.safety_distance_m = non_negative(j["safety_distance_m"], "safety_distance_m");
  if (j.contains("divergence_limit_m")) s.divergence_limit_m = positive(j["divergence_limit_m"], "divergence_limit_m");
  if (j.contains("noise")) read_noise(j["noise"], s);
  check_workspace(s);
}

}  // namespace

bool builtin_scenario(const std::string& name, Scenario& out) {
  if (name != "point" && name != "window") return false;
  out = paper_scene(name);
  return true;
}

bool parse_scenario(const std::string& text, const std::string& name, Scenario& out, std::string& error) {
  Scenario s;
  s = paper_scene("point");  // defaults: the paper's robot, joints, circle and escape; no obstacle
  s.obstacles.clear();
  s.name = name;
  try {
    const json j = json::parse(text);
    read_scenario(j, s);
  } catch (const json::parse_error& e) {
    error = "scenario file '" + name + "' is not valid JSON: " + e.what();
    return false;
  } catch (const std::exception& e) {
    error = "scenario file '" + name + "': " + e.what();
    return false;
  }
  out = s;
  return true;
}

bool load_scenario_file(const std::string& path, Scenario& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open scenario file '" + path + "'";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, out, error);
}

bool resolve_scenario(const std::string& name_or_path, Scenario& out, std::string& error) {
  if (builtin_scenario(name_or_path, out)) return true;
  return load_scenario_file(name_or_path, out, error);
}

}  // namespace ntoa::sim
