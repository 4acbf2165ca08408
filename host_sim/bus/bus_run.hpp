// bus_run.hpp (simulator internals) - the discrete closed loop through the full CAN path: drive emulators
// -> JOINT_STATE frames -> the firmware's ControlLoop -> JOINT_COMMAND frames -> drive emulators, on the
// loopback bus with the fault injector as its hook. Deterministic: the HAL clock is the simulated time.
#pragma once

#include "world/monitor.hpp"

namespace ntoa::sim {

// Bus runs carry the 7-joint, 4-link arms (CellConfig::bus_arm_refusal).
using BusArm = RobotModel<double, 7, 4>;
using BusMonitor = Monitor<BusArm>;

template <typename Scalar>
void run_over_loopback(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                       BusMonitor& m, RunResult& r);

// The drives and the plant alone, on a SocketCAN interface, against an ntoa-controller process; clocked by
// the controller's SYNC (one period of physics per SYNC), timing from kernel receive timestamps.
void run_over_socketcan(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                        BusMonitor& m, RunResult& r);

// The figures a bus run reports come from the TRUE joint state (the drives' axes), evaluated by the same
// scheme in double: f(theta) - r_d(t) and d_m. Shared by the loopback and the SocketCAN runners.
class TruthObserver {
 public:
  TruthObserver(const Scenario& sc, const SchemeParams<double>& params) : sc_(sc) {
    ObstacleSet<double, kMaxObstacles> obstacles;
    for (const auto& ob : sc.obstacles) obstacles.add(ob);
    controller_.configure(sc.bus_model(), params, obstacles);
  }
  StepResult<double, 7> at(double t, const Vector<double, 7>& theta) const {
    return controller_.evaluate({theta, sc_.path.position_m(t), sc_.path.velocity_mps(t), Vector3<double>::Zero()}, Vector3<double>::Zero());
  }

 private:
  const Scenario& sc_;
  NtoaController<RobotModel<double, 7, 4>, kMaxObstacles> controller_;
};

inline Vector<double, 7> drive_positions(const std::vector<DriveEmulator>& drives) {
  Vector<double, 7> theta;
  for (int j = 0; j < 7; ++j) theta(j) = drives[static_cast<std::size_t>(j)].position_rad();
  return theta;
}

// Injected faults (by class), the drives' detections (their counters summed) and the unsafe-command count.
void fill_drive_report(BusReport& b, const FaultInjector& injector, const DriveCounters& drives_total);

// J^+ delta at the true joint state: the paper's realisation error, injected at the drives in joint space.
Vector<double, 7> joint_disturbance(const RobotModel<double, 7, 4>& model, const Vector<double, 7>& theta, const Vector3<double>& delta);

}  // namespace ntoa::sim
