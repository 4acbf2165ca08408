// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/robot_block.hpp - a robot given in full in a scenario file's "robot" object (docs/scenarios.md),
// as ntoa-robot writes it: DH rows in either convention with joint offsets, asymmetric position limits,
// velocity and acceleration limits, the base and tool transforms and the link capsules of eq. (6). Held in
// vectors at run time; block_model<J>() builds the f(theta) of eq. (3) in the host's arm type of J joints and
// a fixed link capacity (arm.hpp), with only the block's links in use.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ntoa/kinematics/robot_spec.hpp"

namespace ntoa::cell {

constexpr int kMinBlockJoints = 6;  // the joint counts the host tools are built for (arm.hpp)
constexpr int kMaxBlockJoints = 8;
constexpr int kMaxArmLinks = 12;  // the link capacity of the host's arm types

struct RobotBlock {
  std::string name;
  DhConvention convention = DhConvention::standard;
  std::vector<JointSpec> joints;
  TransformSpec base;
  TransformSpec tool;
  std::vector<LinkSpec> links;  // between frame origins (0 = base, k = after joint k, joints + 1 = the tool)
  std::string description;      // the block as read, in canonical JSON (keys sorted): equal for equal blocks
};

// Reads a "robot" object; throws FieldError (json_fields.hpp) naming the field, e.g.
// "robot.joints[3]: min_rad must be less than max_rad".
RobotBlock read_robot_block(const nlohmann::json& j);

// The block's model with its links in use first (the rest of the capacity unused).
template <int Joints>
RobotModel<double, Joints, kMaxArmLinks> block_model(const RobotBlock& block) {
  RobotSpec<Joints, kMaxArmLinks> spec{};
  spec.convention = block.convention;
  for (int i = 0; i < Joints; ++i)
    spec.joints[static_cast<std::size_t>(i)] = block.joints.at(static_cast<std::size_t>(i));
  spec.base = block.base;
  spec.tool = block.tool;
  for (std::size_t l = 0; l < block.links.size(); ++l) spec.links.at(l) = block.links[l];
  RobotModel<double, Joints, kMaxArmLinks> model = model_from_spec<double>(spec);
  model.used_links.n = static_cast<int>(block.links.size());
  return model;
}

}  // namespace ntoa::cell
