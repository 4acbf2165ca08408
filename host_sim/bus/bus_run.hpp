// SPDX-License-Identifier: Apache-2.0
// bus_run.hpp (simulator internals) - the discrete closed loop through the full CAN path: drive emulators
// -> JOINT_STATE frames -> the firmware's ControlLoop -> JOINT_COMMAND frames -> drive emulators, on the
// loopback bus with the fault injector as its hook (deterministic: the HAL clock is the simulated time), or
// the drives and the plant alone on a SocketCAN interface against an ntoa-controller process; for any arm
// and either task (TaskDim: the position or the pose task).
#pragma once

#include "ntoa/cell/cell_reference.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"
#include "world/monitor.hpp"

namespace ntoa::sim {

// Bus runs take any arm of the cell, in its host type (cell::ArmModel); the monitor holds `model` by reference.
template <typename Model, typename Scalar, int TaskDim>
void run_over_loopback(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise,
                       const SchemeParams<double>& params, const Model& model, Monitor<Model>& m, RunResult& r);

// The drives and the plant alone, on a SocketCAN interface, against an ntoa-controller process; clocked by
// the controller's SYNC (one period of physics per SYNC), timing from kernel receive timestamps.
template <typename Model, int TaskDim>
void run_over_socketcan(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise,
                        const SchemeParams<double>& params, const Model& model, Monitor<Model>& m, RunResult& r);

// The figures a bus run reports come from the TRUE joint state (the drives' axes), evaluated by the same
// scheme in double: f(theta) - r_d(t), a pose task's orientation error and d_m. Shared by the loopback and
// the SocketCAN runners.
template <typename Model, int TaskDim>
class TruthObserver {
 public:
  static constexpr int kJoints = Model::kJoints;
  using Controller = NtoaController<Model, kMaxObstacles, TaskDim, controller_feature::kAll>;
  TruthObserver(const Scenario& sc, const Model& model, const SchemeParams<double>& params) : sc_(sc), reference_(sc) {
    ObstacleSet<double, kMaxObstacles> obstacles;
    for (const auto& ob : sc.obstacles) obstacles.add(ob);
    controller_.configure(model, params, obstacles);
  }
  // At trajectory time t, the world's clock: d_m from the obstacles where they truly are then.
  typename Controller::Result at(double t, const Vector<double, kJoints>& theta) const {
    for (std::size_t k = 0; k < sc_.motions.size(); ++k) {
      if (sc_.motions[k].moves()) controller_.set_obstacle(static_cast<int>(k), sc_.obstacle_at(k, t));
    }
    typename Controller::Input in{theta, Vector3<double>::Zero(), Vector3<double>::Zero(), Vector3<double>::Zero()};
    app::set_reference(in, reference_.at<double, TaskDim>(t));
    return controller_.evaluate(in, Vector<double, TaskDim>::Zero());
  }

 private:
  const Scenario& sc_;
  cell::CellReference reference_;
  mutable Controller controller_;  // its obstacles move with the world's clock
};

template <int J>
Vector<double, J> drive_positions(const std::vector<DriveEmulator>& drives) {
  Vector<double, J> theta;
  for (int j = 0; j < J; ++j) theta(j) = drives[static_cast<std::size_t>(j)].position_rad();
  return theta;
}

// Injected faults (by class), the drives' detections (their counters summed) and the unsafe-command count.
void fill_drive_report(BusReport& b, const FaultInjector& injector, const DriveCounters& drives_total);

// J^+ delta at the true joint state: the paper's realisation error (on the position rows of the task:
// J^+ [delta; 0] for a pose task), injected at the drives in joint space. Equal to the controller-side
// injection of the direct run whenever the velocity limit is not active.
template <int TaskDim, typename Model>
Vector<double, Model::kJoints> joint_disturbance(const Model& model, const Vector<double, Model::kJoints>& theta,
                                                 const Vector3<double>& delta) {
  constexpr int J = Model::kJoints;
  if (delta.isZero()) return Vector<double, J>::Zero();
  ChainPose<double, J> pose;
  forward_kinematics(model, theta, pose);
  Matrix<double, TaskDim, J> jacobian;
  task_jacobian(pose, jacobian);
  JacobiSvd<double, TaskDim, J> svd;
  svd.compute(jacobian);
  Vector<double, TaskDim> task_delta = Vector<double, TaskDim>::Zero();
  task_delta.template head<3>() = delta;
  return apply_pseudoinverse(svd, task_delta, 0.0);
}

}  // namespace ntoa::sim
