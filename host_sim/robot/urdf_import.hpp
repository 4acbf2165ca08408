// SPDX-License-Identifier: Apache-2.0
// urdf_import.hpp - a URDF chain (read with Debian's urdfdom) as a modified (Craig) DH robot: the joint
// axes at zero configuration give the frames (z along each axis, x along the common normal to the next),
// the frames give the DH rows (robot_model.hpp) and their offsets, and what is left over becomes the base
// and tool transforms. Refused with one line naming the joint: non-revolute joints in the chain (fixed ones
// are folded in), missing or inverted limits, a zero velocity limit; and a chain that does not connect.
#pragma once

#include <string>
#include <vector>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa::robot {

struct ImportedJoint {
  std::string name;
  double a_m = 0, alpha_rad = 0, d_m = 0, theta_offset_rad = 0;
  double min_rad = 0, max_rad = 0, max_velocity_radps = 0, max_acceleration_radps2 = 0;
};

struct ImportedLink {
  int from_frame = 0;  // frame origins; Joints + 1 is the tool frame
  int to_frame = 0;
  double radius_m = 0;
};

struct ImportedRobot {
  std::string name;
  std::string source;  // "FILE (base LINK, tip LINK)"
  std::vector<ImportedJoint> joints;
  RigidTransform<double> base;
  RigidTransform<double> tool;
  std::vector<ImportedLink> links;  // between consecutive frame origins that differ
};

struct ImportOptions {
  std::string base_link;
  std::string tip_link;
  double max_acceleration_radps2 = 5.0;  // URDF has no acceleration limits
  double link_radius_m = 0.0;
};

// Reads `urdf_text` (labelled `file` in messages); false with a one-line `error` on anything refused.
bool import_urdf(const std::string& urdf_text, const std::string& file, const ImportOptions& options,
                 ImportedRobot& out, std::string& error);

// The robot as a scenario file's "robot" block (docs/scenarios.md).
std::string robot_block_json(const ImportedRobot& robot);
// The robot as a C++ header holding a constexpr RobotSpec and its model function, in namespace ntoa::robots.
std::string robot_header(const ImportedRobot& robot, const std::string& identifier);
// The spec and model names of a snake_case identifier, as the built-in robots are named: "wall_arm" gives
// kWallArmSpec, WallArmModel<Scalar> and wall_arm_model<Scalar>().
std::string camel_case(const std::string& identifier);

}  // namespace ntoa::robot
