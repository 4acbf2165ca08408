// SPDX-License-Identifier: Apache-2.0
// robot_block.cpp - a scenario file's "robot" block read field by field (robot_block.hpp): the joints, the base and
// tool transforms and the links (without any: the segments between frame origins that differ).
#include "ntoa/cell/robot_block.hpp"

#include <cmath>

#include "ntoa/cell/json_fields.hpp"

namespace ntoa::cell {

namespace {

JointSpec read_joint(const json& j, const std::string& where) {
  only_keys(j, where,
            {"name", "a_m", "alpha_rad", "d_m", "theta_offset_rad", "min_rad", "max_rad", "max_velocity_radps",
             "max_acceleration_radps2"});
  if (j.contains("name") && !j["name"].is_string()) throw FieldError(where + ".name: expected a string");
  JointSpec s{};
  s.a_m = number(field(j, "a_m", where), where + ".a_m");
  s.alpha_rad = number(field(j, "alpha_rad", where), where + ".alpha_rad");
  s.d_m = number(field(j, "d_m", where), where + ".d_m");
  s.theta_offset_rad =
      j.contains("theta_offset_rad") ? number(j["theta_offset_rad"], where + ".theta_offset_rad") : 0.0;
  s.min_rad = number(field(j, "min_rad", where), where + ".min_rad");
  s.max_rad = number(field(j, "max_rad", where), where + ".max_rad");
  if (!(s.min_rad < s.max_rad)) throw FieldError(where + ": min_rad must be less than max_rad");
  s.max_velocity_radps = positive(field(j, "max_velocity_radps", where), where + ".max_velocity_radps");
  s.max_acceleration_radps2 = positive(field(j, "max_acceleration_radps2", where), where + ".max_acceleration_radps2");
  return s;
}

// {"position_m": [x, y, z], "rpy_rad": [roll, pitch, yaw]}, both optional (rpy_rotation).
TransformSpec read_transform(const json& j, const std::string& where) {
  only_keys(j, where, {"position_m", "rpy_rad"});
  TransformSpec t;
  if (j.contains("position_m")) {
    const auto p = vec<3>(j["position_m"], where + ".position_m");
    for (int i = 0; i < 3; ++i) t.position_m[i] = p(i);
  }
  if (j.contains("rpy_rad")) {
    const Matrix3<double> r = rpy_rotation(j["rpy_rad"], where + ".rpy_rad");
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) t.rotation[row][col] = r(row, col);
    }
  }
  return t;
}

int frame_index(const json& j, int joints, const std::string& where) {
  if (!j.is_number_integer() || j.get<long long>() < 0 || j.get<long long>() > joints + 1) {
    throw FieldError(where + ": expected a frame from 0 (the base) to " + std::to_string(joints + 1) + " (the tool)");
  }
  return j.get<int>();
}

std::vector<LinkSpec> read_links(const json& list, int joints) {
  if (!list.is_array()) throw FieldError("robot.links: expected an array");
  if (list.size() > static_cast<std::size_t>(kMaxArmLinks)) {
    throw FieldError("robot.links: at most " + std::to_string(kMaxArmLinks) + " links");
  }
  std::vector<LinkSpec> links;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "robot.links[" + std::to_string(i) + "]";
    only_keys(list[i], where, {"from", "to", "radius_m"});
    const int from = frame_index(field(list[i], "from", where), joints, where + ".from");
    const int to = frame_index(field(list[i], "to", where), joints, where + ".to");
    if (from == to) throw FieldError(where + ": from and to must be different frames");
    const double radius = list[i].contains("radius_m") ? non_negative(list[i]["radius_m"], where + ".radius_m") : 0.0;
    links.push_back(frame_link(from, to, radius));
  }
  return links;
}

// Without "links": the segments between consecutive frame origins that differ (a row with a = d = 0, or a
// tool without an offset, moves no origin), with zero radius.
std::vector<LinkSpec> default_links(const RobotBlock& b) {
  std::vector<LinkSpec> links;
  const int joints = static_cast<int>(b.joints.size());
  for (int k = 0; k < joints; ++k) {
    const JointSpec& j = b.joints[static_cast<std::size_t>(k)];
    if (j.a_m != 0.0 || j.d_m != 0.0) links.push_back(frame_link(k, k + 1));
  }
  const double* p = b.tool.position_m;
  if (p[0] != 0.0 || p[1] != 0.0 || p[2] != 0.0) links.push_back(frame_link(joints, joints + 1));
  return links;
}

}  // namespace

RobotBlock read_robot_block(const json& j) {
  only_keys(j, "robot", {"name", "convention", "joints", "base", "tool", "links"});
  RobotBlock b;
  b.description = j.dump();
  b.name = "custom";
  if (j.contains("name")) {
    if (!j["name"].is_string() || j["name"].get<std::string>().empty())
      throw FieldError("robot.name: expected a non-empty string");
    b.name = j["name"];
  }
  const json& convention = field(j, "convention", "robot");
  if (!convention.is_string() ||
      !enum_from_name(convention.get<std::string>().c_str(), kDhConventionNames, b.convention)) {
    throw FieldError("robot.convention: expected \"standard\" or \"modified\"");
  }
  const json& joints = field(j, "joints", "robot");
  if (!joints.is_array() || joints.size() < static_cast<std::size_t>(kMinBlockJoints) ||
      joints.size() > static_cast<std::size_t>(kMaxBlockJoints)) {
    throw FieldError("robot.joints: expected an array of " + std::to_string(kMinBlockJoints) + " to " +
                     std::to_string(kMaxBlockJoints) + " joints (the joint counts this build runs)");
  }
  for (std::size_t i = 0; i < joints.size(); ++i)
    b.joints.push_back(read_joint(joints[i], "robot.joints[" + std::to_string(i) + "]"));
  if (j.contains("base")) b.base = read_transform(j["base"], "robot.base");
  if (j.contains("tool")) b.tool = read_transform(j["tool"], "robot.tool");
  b.links = j.contains("links") ? read_links(j["links"], static_cast<int>(b.joints.size())) : default_links(b);
  if (b.links.empty()) throw FieldError("robot.links: the arm needs at least one link");
  return b;
}

}  // namespace ntoa::cell
