// ntoa/cell/arm.hpp - the arms a cell may name and the task it runs. Each built-in robot has its own
// compile-time joint and link counts (robot_spec.hpp: the f(theta) of eq. 3 and the links of eq. 6);
// visit_arm calls a generic function with the named arm's model, so a host instantiates its code per arm
// while the firmware's types stay fixed-size. The task is the paper's position (m = 3) or the full pose
// (m = 6, orientation_error.hpp).
#pragma once

#include <array>
#include <string>

#include "ntoa/control/step_result.hpp"
#include "ntoa/enum_names.hpp"
#include "ntoa/kinematics/iiwa14.hpp"
#include "ntoa/kinematics/pa10.hpp"
#include "ntoa/kinematics/panda.hpp"
#include "ntoa/kinematics/ur5e.hpp"

namespace ntoa::cell {

inline constexpr std::array<const char*, 4> kRobotNames{{"pa10", "iiwa14", "panda", "ur5e"}};

enum class TaskKind { position, pose };
inline constexpr std::array<const char*, 2> kTaskNames{{"position", "pose"}};
inline const char* to_string(TaskKind t) { return enum_name(t, kTaskNames); }
constexpr int task_dimension(TaskKind t) { return t == TaskKind::pose ? kPoseTask : kPositionTask; }

inline bool is_robot_name(const std::string& name) {
  for (const char* n : kRobotNames) {
    if (name == n) return true;
  }
  return false;
}

// f(model) with `robot`'s model in double, in the model type of full features (what every arm widens to);
// `tool_length_m` applies to the PA10. An unknown name is the PA10's (callers check is_robot_name first).
template <typename F>
decltype(auto) visit_arm(const std::string& robot, double tool_length_m, F&& f) {
  if (robot == "iiwa14") return f(RobotModel<double, 7, 4>(iiwa14_model<double>()));
  if (robot == "panda") return f(RobotModel<double, kPandaJoints, kPandaLinks>(panda_model<double>()));
  if (robot == "ur5e") return f(RobotModel<double, kUr5eJoints, kUr5eLinks>(ur5e_model<double>()));
  return f(RobotModel<double, kPa10Joints, kPa10Links>(pa10_model<double>(tool_length_m)));
}

// f(std::integral_constant<int, m>) for the task's dimension m.
template <typename F>
decltype(auto) visit_task(TaskKind task, F&& f) {
  if (task == TaskKind::pose) return f(std::integral_constant<int, kPoseTask>{});
  return f(std::integral_constant<int, kPositionTask>{});
}

}  // namespace ntoa::cell
