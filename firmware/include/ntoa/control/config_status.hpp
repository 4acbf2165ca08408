// SPDX-License-Identifier: Apache-2.0
// ntoa/control/config_status.hpp - what configure() answers, for the controller and the control loop alike:
// ok, or the first thing it refused (the field behind it: ParamsField, app::LoopConfigField).
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/enum_names.hpp"

namespace ntoa {

// invalid_loop_config: ControlLoop::configure refused its LoopConfig (refused_field() names the field).
// not_configured: a runtime update (set_obstacles) before configure().
enum class ConfigStatus : std::uint8_t {
  ok,
  invalid_model,
  invalid_params,
  invalid_obstacle,
  invalid_loop_config,
  not_configured,
  count
};
inline constexpr EnumNames<ConfigStatus> kConfigStatusNames{
    {"ok", "invalid_model", "invalid_params", "invalid_obstacle", "invalid_loop_config", "not_configured"}};
static_assert(names_complete(kConfigStatusNames), "every ConfigStatus has a name");
constexpr const char* to_string(ConfigStatus s) { return enum_name(s, kConfigStatusNames); }

}  // namespace ntoa
