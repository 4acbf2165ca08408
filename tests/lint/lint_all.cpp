// SPDX-License-Identifier: Apache-2.0
// The translation unit the static analysers read (tests/lint/run_lint.sh): every firmware and HAL header,
// with the control loop instantiated for the three scalar types the targets ship, so that clang-tidy and
// cppcheck see each template's code for real.
#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/hal/log_sink.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/hal/watchdog.hpp"
#include "ntoa/avoidance/velocity_damper.hpp"
#include "ntoa/avoidance/clearance_constraint.hpp"
#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/avoidance/clearance_margin.hpp"
#include "ntoa/linalg/dense_qp.hpp"
#include "ntoa/ntoa.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/crc8.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/frame_length.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/scalar/scalar_kind.hpp"
#include "ntoa/task/circle_path.hpp"
#include "ntoa/task/paper_scenes.hpp"

template class ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1, ntoa::kPositionTask, ntoa::controller_feature::kAll>;
template class ntoa::app::ControlLoop<ntoa::Pa10Model<float>, 1, ntoa::kPositionTask, ntoa::controller_feature::kAll>;
template class ntoa::app::ControlLoop<ntoa::Pa10Model<ntoa::Q32>, 1, ntoa::kPositionTask,
                                      ntoa::controller_feature::kAll>;
template class ntoa::hal::LoopbackBus<8, 16>;
template class ntoa::DenseQp<double, 8, 32>;
template class ntoa::DenseQp<float, 8, 32>;
template class ntoa::DenseQp<ntoa::Q32, 8, 32>;
