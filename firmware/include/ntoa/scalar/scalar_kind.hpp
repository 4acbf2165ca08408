// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/scalar_kind.hpp - the three arithmetics the firmware is built in, as a value a program picks
// at run time (a command line's --scalar): double, float, or the Q31.32 fixed-point type (fixed_point.hpp).
#pragma once

#include <array>

#include "ntoa/enum_names.hpp"

namespace ntoa {

enum class ScalarKind { double_, float_, fixed, count };
inline constexpr EnumNames<ScalarKind> kScalarKindNames{{"double", "float", "fixed"}};
static_assert(names_complete(kScalarKindNames), "every ScalarKind has a name");
constexpr const char* to_string(ScalarKind s) { return enum_name(s, kScalarKindNames); }

}  // namespace ntoa
