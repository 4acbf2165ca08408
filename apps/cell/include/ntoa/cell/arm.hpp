// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/arm.hpp - the arms a cell may name or describe and the task it runs. Each built-in robot has its
// own compile-time joint and link counts (robot_spec.hpp: the f(theta) of eq. 3 and the links of eq. 6); a
// robot block (robot_block.hpp) has 6 to 8 joints and up to kMaxArmLinks links. visit_arm calls a generic
// function with the arm's model in the host's type for its joint count (ArmModel: every feature, a fixed
// link capacity with the arm's links in use), so a host instantiates its code once per joint count while
// the firmware's types stay fixed-size. The task is the paper's position (m = 3) or the full pose (m = 6,
// orientation_error.hpp).
#pragma once

#include <array>
#include <string>

#include "ntoa/cell/robot_block.hpp"
#include "ntoa/control/step_result.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/robots/ur5e.hpp"

namespace ntoa::cell {

inline constexpr std::array<const char*, 4> kRobotNames{{"pa10", "iiwa14", "panda", "ur5e"}};

enum class TaskKind { position, pose, count };
inline constexpr EnumNames<TaskKind> kTaskNames{{"position", "pose"}};
static_assert(names_complete(kTaskNames), "every TaskKind has a name");
inline const char* to_string(TaskKind t) { return enum_name(t, kTaskNames); }
constexpr int task_dimension(TaskKind t) { return t == TaskKind::pose ? kPoseTask : kPositionTask; }

inline bool is_robot_name(const std::string& name) {
  for (const char* n : kRobotNames) {
    if (name == n) return true;
  }
  return false;
}

template <int Joints>
using ArmModel = RobotModel<double, Joints, kMaxArmLinks>;

// A built-in model in the arm type of its joint count, its links first and in use.
template <int Joints, int Links, unsigned Features>
ArmModel<Joints> as_arm_model(const RobotModel<double, Joints, Links, Features>& built_in) {
  static_assert(Links <= kMaxArmLinks, "a built-in arm fits the host's link capacity");
  return with_link_capacity<kMaxArmLinks>(built_in);
}

// f(model) with built-in `robot`'s model in double (ArmModel); `tool_length_m` applies to the PA10. An
// unknown name is the PA10's (callers check is_robot_name first).
template <typename F>
decltype(auto) visit_arm(const std::string& robot, double tool_length_m, F&& f) {
  if (robot == "iiwa14") return f(as_arm_model(iiwa14_model<double>()));
  if (robot == "panda") return f(as_arm_model(panda_model<double>()));
  if (robot == "ur5e") return f(as_arm_model(ur5e_model<double>()));
  return f(as_arm_model(pa10_model<double>(tool_length_m)));
}

// f(model) with a robot block's model (ArmModel of its joint count; read_robot_block checked it is 6 to 8).
template <typename F>
decltype(auto) visit_arm(const RobotBlock& block, F&& f) {
  if (block.joints.size() == 6) return f(block_model<6>(block));
  if (block.joints.size() == 8) return f(block_model<8>(block));
  return f(block_model<7>(block));
}

// f(std::integral_constant<int, m>) for the task's dimension m.
template <typename F>
decltype(auto) visit_task(TaskKind task, F&& f) {
  if (task == TaskKind::pose) return f(std::integral_constant<int, kPoseTask>{});
  return f(std::integral_constant<int, kPositionTask>{});
}

}  // namespace ntoa::cell
