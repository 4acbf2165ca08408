// SPDX-License-Identifier: Apache-2.0
// joint_state_ids.hpp - the JOINT_STATE ids and E2E protectors of J drives, from the message table's constants
// (protocol/messages.hpp: drive j, 0-based, answers on kJointStateBase + 1 + j), as the tests that play drives
// by hand need them.
#pragma once

#include <array>
#include <cstdint>
#include <utility>

#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::test {

constexpr std::uint16_t joint_state_id(int joint) {
  return static_cast<std::uint16_t>(protocol::kJointStateBase + 1 + joint);
}

template <int J>
constexpr std::array<std::uint32_t, J> joint_state_ids() {
  std::array<std::uint32_t, J> ids{};
  for (int j = 0; j < J; ++j) ids[static_cast<std::size_t>(j)] = joint_state_id(j);
  return ids;
}

namespace detail {
template <std::size_t... Joint>
std::array<protocol::E2eProtector, sizeof...(Joint)> joint_state_protectors(std::index_sequence<Joint...>) {
  return {{protocol::E2eProtector(joint_state_id(static_cast<int>(Joint)))...}};
}
}  // namespace detail

// One protector per drive, each with its drive's data id.
template <int J>
std::array<protocol::E2eProtector, J> joint_state_protectors() {
  return detail::joint_state_protectors(std::make_index_sequence<J>{});
}

}  // namespace ntoa::test
