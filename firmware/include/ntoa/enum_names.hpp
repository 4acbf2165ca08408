// SPDX-License-Identifier: Apache-2.0
// ntoa/enum_names.hpp - one pattern for the names of enumerators (status values, states, reasons, kinds):
// each enum keeps its names once, in declaration order, in a constexpr table beside it, and its
// to_string is one enum_name() call; parsing a name back is enum_from_name(). A value outside the table
// (or a table entry left empty) reads "unknown".
#pragma once

#include <array>
#include <cstddef>

namespace ntoa {

// The names table of an enum that ends in a `count` sentinel: one entry per enumerator before it. A table
// given fewer names leaves the rest null, which names_complete() finds: each table is checked by a
// static_assert beside it, so an enumerator added without a name does not compile.
template <typename Enum>
using EnumNames = std::array<const char*, static_cast<std::size_t>(Enum::count)>;

template <std::size_t N>
constexpr bool names_complete(const std::array<const char*, N>& names) {
  for (const char* n : names) {
    if (n == nullptr || *n == '\0') return false;
  }
  return true;
}

template <typename Enum, std::size_t N>
constexpr const char* enum_name(Enum value, const std::array<const char*, N>& names) {
  const auto i = static_cast<std::size_t>(value);
  if (i >= N || names[i] == nullptr) return "unknown";
  // cppcheck 2.10 takes the array's element for an integer here; it is a const char*.
  // cppcheck-suppress CastIntegerToAddressAtReturn
  return names[i];
}

// The enumerator whose name is `text`; false when there is none.
template <typename Enum, std::size_t N>
constexpr bool enum_from_name(const char* text, const std::array<const char*, N>& names, Enum& out) {
  for (std::size_t i = 0; i < N; ++i) {
    const char* a = names[i];
    const char* b = text;
    if (a == nullptr) continue;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == '\0' && *b == '\0') {
      out = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

}  // namespace ntoa
