// SPDX-License-Identifier: Apache-2.0
// soak_rig.hpp (ntoa-soak internals) - the soak's rig: the control loop and a drive per joint on the loopback
// bus (sim::CycleRig), each receiver reading the bus through a tap that records its E2E verdicts
// (sim::ReceiveTap), and the drives' counters summed over the episodes (each episode boots new drives).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ntoa/cell/arm_instances.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/sim/cycle_rig.hpp"
#include "ntoa/sim/drive_emulator.hpp"
#include "ntoa/sim/receive_tap.hpp"

namespace ntoa::soak {

constexpr int kController = 0;  // the controller's port on the bus; drive j (0-based) is on port 1 + j

// The receivers' reject counters, for the taps between them and the bus (sim::ReceiveTap).
template <typename Scalar, int J>
struct LoopCounts final : sim::E2eCountSource {
  const cell::ArmLoop<Scalar, J>* loop = nullptr;
  sim::E2eCounts e2e_counts() const override {
    return {loop->rejected(app::Reject::repeated), loop->rejected(app::Reject::wrong_sequence),
            loop->rejected(app::Reject::wrong_crc), loop->rejected(app::Reject::out_of_range)};
  }
};

struct DriveCounts final : sim::E2eCountSource {
  sim::DriveEmulator* const* drive = nullptr;  // the slot: drives are replaced every episode
  sim::E2eCounts e2e_counts() const override {
    const sim::DriveCounters& c = (*drive)->counters();
    return {c.repeated, c.wrong_sequence, c.wrong_crc, 0};
  }
};

// The joint states' ids, drive 1 first (an arm of J joints uses the first J).
constexpr std::array<std::uint32_t, protocol::kMaxBusJoints> state_ids() {
  std::array<std::uint32_t, protocol::kMaxBusJoints> ids{};
  for (std::size_t j = 0; j < ids.size(); ++j) ids[j] = static_cast<std::uint32_t>(protocol::kJointStateBase + 1 + j);
  return ids;
}
constexpr std::array<std::uint32_t, protocol::kMaxBusJoints> kStateIds = state_ids();
constexpr std::uint32_t kDriveStreamIds[2] = {protocol::kSyncId, protocol::kJointCommandId};

// The controller and every drive read the bus through a tap.
template <typename Scalar, int J>
struct Rig {
  Rig() {
    controller_tap.attach(cycle.bus().port(kController), kStateIds.data(), J);
    loop_counts.loop = &cycle.loop();
    controller_tap.set_source(loop_counts);
    for (int j = 0; j < J; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      drive_taps[jj].attach(cycle.bus().port(1 + j), kDriveStreamIds, 2);
      drive_counts[jj].drive = cycle.drive_slot(j);
      drive_ports[jj] = &drive_taps[jj];
    }
  }
  cell::ArmLoop<Scalar, J>& loop() { return cycle.loop(); }
  const cell::ArmLoop<Scalar, J>& loop() const { return cycle.loop(); }

  sim::SettableClock clock;
  sim::ReceiveTap controller_tap;
  sim::CycleRig<cell::ArmControllerModel<Scalar, J>, cell::kMaxObstacles> cycle{clock, controller_tap};
  LoopCounts<Scalar, J> loop_counts;
  std::array<sim::ReceiveTap, J> drive_taps;
  std::array<DriveCounts, J> drive_counts;
  std::array<hal::CanPort*, J> drive_ports{};
  sim::DriveCounters retired;  // counters of the drives of finished episodes
};

template <typename Scalar, int J>
void home_drives(Rig<Scalar, J>& rig, const cell::ArmModel<J>& model, const Vector<double, J>& home_rad) {
  if (rig.cycle.has_drives()) {
    for (int j = 0; j < J; ++j) {
      const auto& c = rig.cycle.drive(j).counters();
      rig.retired.wrong_crc += c.wrong_crc;
      rig.retired.repeated += c.repeated;
      rig.retired.commands_lost += c.commands_lost;
    }
  }
  rig.cycle.boot_drives(home_rad, model.joint_velocity_max_radps, sim::DriveConfig{}, rig.drive_ports.data());
  for (std::size_t j = 0; j < J; ++j) rig.drive_taps[j].set_source(rig.drive_counts[j]);
}

template <typename Scalar, int J>
long drives_total(const Rig<Scalar, J>& rig, long sim::DriveCounters::*field) {
  long n = rig.retired.*field;
  for (int j = 0; j < J; ++j) n += rig.cycle.drive(j).counters().*field;
  return n;
}

}  // namespace ntoa::soak
