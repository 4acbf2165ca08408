// ntoa-controller's cycles for arms of 8 joints (controller_run.hpp).
#include "controller_run.hpp"

template int ntoa::controller::run_arm<8>(const Options&, const cell::CellConfig&, const cell::ArmModel<8>&);
