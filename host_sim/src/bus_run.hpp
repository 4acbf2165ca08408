// bus_run.hpp (simulator internals) - the discrete closed loop through the full CAN path: drive emulators
// -> JOINT_STATE frames -> the firmware's ControlLoop -> JOINT_COMMAND frames -> drive emulators, on the
// loopback bus with the fault injector as its hook. Deterministic: the HAL clock is the simulated time.
#pragma once

#include "monitor.hpp"

namespace ntoa::sim {

template <typename Scalar>
void run_over_loopback(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                       Monitor& m, RunResult& r);

// The drives and the plant alone, on a SocketCAN interface, against an ntoa-controller process; clocked by
// the controller's SYNC (one period of physics per SYNC), timing from kernel receive timestamps.
void run_over_socketcan(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                        Monitor& m, RunResult& r);

// Injected faults (by class), the drives' detections and the unsafe-command count into the report.
void fill_drive_report(BusReport& b, const FaultInjector& injector, const std::vector<DriveEmulator>& drives);

// J^+ delta at the true joint state: the paper's realisation error, injected at the drives in joint space.
Vector<double, 7> joint_disturbance(const RobotModel<double, 7, 4>& model, const Vector<double, 7>& theta, const Vector3<double>& delta);

}  // namespace ntoa::sim
