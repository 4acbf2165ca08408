// bus_run.hpp (simulator internals) - the discrete closed loop through the full CAN path: drive emulators
// -> JOINT_STATE frames -> the firmware's ControlLoop -> JOINT_COMMAND frames -> drive emulators, on the
// loopback bus with the fault injector as its hook. Deterministic: the HAL clock is the simulated time.
#pragma once

#include "monitor.hpp"

namespace ntoa::sim {

template <typename Scalar>
void run_over_loopback(const Scenario& sc, const RunOptions& o, const NoiseSpec& noise, const SchemeParams<double>& params,
                       Monitor& m, RunResult& r);

}  // namespace ntoa::sim
