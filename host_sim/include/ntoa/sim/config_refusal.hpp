// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/config_refusal.hpp - the one line a refused controller configuration is reported with: the
// ConfigStatus and the field behind it (a scheme parameter, or the loop configuration's field).
#pragma once

#include <string>

#include "ntoa/control/ntoa_controller.hpp"

namespace ntoa::sim {

// "controller configuration rejected: invalid_params (kp (finite, >= 0))"; `loop_field` names the
// LoopConfig field of an invalid_loop_config.
template <typename Controller>
std::string config_refusal(ConfigStatus cs, const typename Controller::Params& params,
                           const char* loop_field = nullptr) {
  std::string text = std::string("controller configuration rejected: ") + ntoa::to_string(cs);
  if (cs == ConfigStatus::invalid_params)
    text += std::string(" (") + to_string(Controller::refused_field(params)) + ")";
  if (cs == ConfigStatus::invalid_loop_config && loop_field != nullptr) text += std::string(" (") + loop_field + ")";
  return text;
}

}  // namespace ntoa::sim
