// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/config_refusal.hpp - the refusal a refused controller configuration is reported with: the
// ConfigStatus and the field behind it (a scheme parameter, or the loop configuration's field).
#pragma once

#include <optional>
#include <string>

#include "ntoa/cell/refusal.hpp"
#include "ntoa/control/ntoa_controller.hpp"

namespace ntoa::sim {

// The field a names table entry names: its first word ("kp (finite, >= 0)" -> "kp").
inline std::string first_word(const char* name) {
  const std::string text = name;
  return text.substr(0, text.find(' '));
}

// nullopt for ok, else "controller configuration rejected: invalid_params (kp (finite, >= 0))", refusing the
// scheme parameter ("kp"), the LoopConfig field `loop_field` names for an invalid_loop_config, the robot for
// an invalid model and the obstacles for an invalid obstacle.
template <typename Controller>
cell::MaybeRefusal config_refusal(ConfigStatus cs, const typename Controller::Params& params,
                                  const char* loop_field = nullptr) {
  if (cs == ConfigStatus::ok) return std::nullopt;
  std::string text = std::string("controller configuration rejected: ") + ntoa::to_string(cs);
  std::string field = cs == ConfigStatus::invalid_model ? "robot" : "obstacles";
  if (cs == ConfigStatus::invalid_params) {
    const char* name = to_string(Controller::refused_field(params));
    text += std::string(" (") + name + ")";
    field = first_word(name);
  }
  if (cs == ConfigStatus::invalid_loop_config) {
    field = loop_field != nullptr ? first_word(loop_field) : "LoopConfig";
    if (loop_field != nullptr) text += std::string(" (") + loop_field + ")";
  }
  return cell::Refusal::in_words(field, text);
}

}  // namespace ntoa::sim
