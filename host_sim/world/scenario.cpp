// SPDX-License-Identifier: Apache-2.0
// scenario.cpp - the scenes a run is given (scenario.hpp): the paper's point and window with the noises of
// sec. 4.1 and 4.2, the extended and cell scenes, and a JSON file's cell, noise and rate fields read by name.
#include "ntoa/sim/scenario.hpp"

#include <cstdio>
#include <stdexcept>

#include "ntoa/cell/json_fields.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/task/paper_scenes.hpp"

namespace ntoa::sim {

NoiseSpec Scenario::noise(NoiseKind kind) const {
  switch (kind) {
    case NoiseKind::zero: return NoiseSpec{};
    case NoiseKind::constant: return constant_noise;
    case NoiseKind::time_varying: return time_varying_noise;
    case NoiseKind::random: return random_noise;
    case NoiseKind::count: break;
  }
  return NoiseSpec{};
}

namespace {

using cell::FieldError;
using cell::json;
using cell::non_negative;
using cell::number;
using cell::only_keys;
using cell::positive;
using cell::vec;

// The paper's scenes, with the noises of sec. 4.1 (point) and 4.2 (window).
Scenario paper_scene(const std::string& name) {
  Scenario s;
  cell::paper_cell(name, s);
  s.safety_distance_m = kSafetyDistance_m;
  s.constant_noise.kind = NoiseKind::constant;
  s.time_varying_noise.kind = NoiseKind::time_varying;
  s.random_noise.kind = NoiseKind::random;
  if (name == "point") {
    s.constant_noise.constant_mps = Vector3<double>(0.10, 0.15, 0.20);
  } else {
    s.constant_noise.constant_mps = Vector3<double>(0.1, 0.2, 0.3);
    s.time_varying_noise.cosine = true;
  }
  return s;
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
    if (t.contains("amplitude_mps"))
      s.time_varying_noise.amplitude_mps = vec<3>(t["amplitude_mps"], "noise.time_varying.amplitude_mps");
    if (t.contains("frequency_radps"))
      s.time_varying_noise.frequency_radps = vec<3>(t["frequency_radps"], "noise.time_varying.frequency_radps");
    if (t.contains("function")) {
      const json& f = t["function"];
      if (!f.is_string() || (f != "sin" && f != "cos"))
        throw FieldError("noise.time_varying.function: expected \"sin\" or \"cos\"");
      s.time_varying_noise.cosine = f == "cos";
    }
  }
  if (j.contains("random")) {
    const json& r = j["random"];
    only_keys(r, "noise.random", {"bound_mps", "hold_s", "seed"});
    if (r.contains("bound_mps"))
      s.random_noise.random_bound_mps = non_negative(r["bound_mps"], "noise.random.bound_mps");
    if (r.contains("hold_s")) s.random_noise.random_hold_s = positive(r["hold_s"], "noise.random.hold_s");
    if (r.contains("seed")) {
      if (!r["seed"].is_number_unsigned()) throw FieldError("noise.random.seed: expected a non-negative integer");
      s.random_noise.seed = r["seed"].get<std::uint64_t>();
    }
  }
}

double rate_within(const json& j, const char* key, double lo, double hi) {
  const double r = number(j.at(key), key);
  if (!(r >= lo && r <= hi)) {
    char b[96];
    std::snprintf(b, sizeof b, "%s: %g is not in [%g, %g] Hz", key, r, lo, hi);
    throw FieldError(b);
  }
  return r;
}

void read_cell_rates(const json& j, Scenario& s) {
  if (j.contains("setpoint_rate_hz"))
    s.setpoint_rate_hz = rate_within(j, "setpoint_rate_hz", 50, protocol::kSetpointMaxPerSecond);
  if (!j.contains("obstacle_rate_hz")) return;
  s.obstacle_rate_hz = rate_within(j, "obstacle_rate_hz", 10, protocol::kObstacleUpdatesMaxPerSecond);
  std::size_t perceived = 0;
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) perceived += s.is_perceived(k) ? 1 : 0;
  const double per_second = s.obstacle_rate_hz * static_cast<double>(perceived);
  if (per_second > protocol::kObstacleUpdatesMaxPerSecond) {
    char b[160];
    std::snprintf(b, sizeof b,
                  "obstacle_rate_hz: %zu perceived obstacles at %g Hz are %g updates/s, beyond the bus budget of %d/s",
                  perceived, s.obstacle_rate_hz, per_second, protocol::kObstacleUpdatesMaxPerSecond);
    throw FieldError(b);
  }
}

void read_scenario(const json& j, Scenario& s) {
  only_keys(j, "scenario", cell::scenario_fields());
  if (j.contains("extends")) {
    if (!j["extends"].is_string() || !builtin_scenario(j["extends"].get<std::string>(), s)) {
      throw FieldError("extends: expected \"point\" or \"window\"");
    }
  }
  cell::read_cell_fields(j, s);
  if (j.contains("safety_distance_m")) s.safety_distance_m = non_negative(j["safety_distance_m"], "safety_distance_m");
  if (j.contains("divergence_limit_m")) s.divergence_limit_m = positive(j["divergence_limit_m"], "divergence_limit_m");
  if (j.contains("divergence_limit_rad"))
    s.divergence_limit_rad = positive(j["divergence_limit_rad"], "divergence_limit_rad");
  if (j.contains("noise")) read_noise(j["noise"], s);
  read_cell_rates(j, s);
}

// The extended scenes, in the order of kExtendedScenarioNames. The window needs a stronger escape than the
// paper's (v0 6 m/s, d1 0.25 m): the pose task leaves the Panda one null-space dimension.
const char* const kExtendedScenes[] = {
    R"({"name": "panda_pose_point", "robot": "panda", "task": "pose", "path": {"radius_m": 0.1},
        "obstacles": [{"type": "point", "position_m": [-0.002, 0.074, 0.67]}]})",
    R"({"name": "panda_pose_window", "robot": "panda", "task": "pose", "path": {"radius_m": 0.1},
        "escape": {"d1_m": 0.25, "v0_mps": 6},
        "obstacles": [{"type": "window", "corners_m": [[-0.05, -0.11, 0.53], [-0.05, 0.09, 0.53], [-0.05, 0.09, 0.74],
                                                        [-0.05, -0.11, 0.74]]}]})",
    R"({"name": "ur5e_position_elbow", "robot": "ur5e", "path": {"radius_m": 0.1},
        "obstacles": [{"type": "point", "position_m": [-0.352, 0.068, 0.568]}]})"};

// A built-in scene from its JSON (one that does not parse is a bug); false when there is none (`text` null).
bool builtin_text_scene(const char* text, const std::string& name, Scenario& out) {
  std::string error;
  if (text == nullptr) return false;
  if (!parse_scenario(text, name, out, error)) throw std::logic_error("built-in scene " + error);
  return true;
}

}  // namespace

bool extended_scenario(const std::string& name, Scenario& out) {
  for (std::size_t i = 0; i < kExtendedScenarioNames.size(); ++i) {
    if (name == kExtendedScenarioNames[i]) return builtin_text_scene(kExtendedScenes[i], name, out);
  }
  return false;
}

bool cell_scenario(const std::string& name, Scenario& out) {
  return builtin_text_scene(cell::cell_scene_text(name), name, out);
}

bool builtin_scenario(const std::string& name, Scenario& out) {
  if (name != "point" && name != "window") return false;
  out = paper_scene(name);
  return true;
}

bool parse_scenario(const std::string& text, const std::string& name, Scenario& out, std::string& error) {
  Scenario s = paper_scene("point");  // defaults: the paper's robot, joints, circle, escape and noises; no obstacle
  s.obstacles.clear();
  s.name = name;
  if (!cell::parse_json_text(
          text, name, [&s](const json& j) { read_scenario(j, s); }, error))
    return false;
  out = s;
  return true;
}

bool load_scenario_file(const std::string& path, Scenario& out, std::string& error) {
  std::string text;
  return cell::read_text_file(path, text, error) && parse_scenario(text, path, out, error);
}

bool resolve_scenario(const std::string& name_or_path, Scenario& out, std::string& error) {
  if (builtin_scenario(name_or_path, out) || extended_scenario(name_or_path, out) || cell_scenario(name_or_path, out))
    return true;
  return load_scenario_file(name_or_path, out, error);
}

}  // namespace ntoa::sim
