// SPDX-License-Identifier: Apache-2.0
// loop_rig.hpp - what the control loop's tests share (loop_*_test.cpp, one translation unit per behaviour): the
// PA10's loop of a position or pose task on a loopback bus whose drives are played by hand, one cycle at a time
// (all drives answering, all but one, a frame corrupted or aged), with every frame the loop sent and its command.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/pa10.hpp"
#include "fake_clock.hpp"
#include "joint_state_ids.hpp"
#include "pa10_loops.hpp"
#include "recording_port.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

namespace ntoa::test::loop_rig {

template <int TaskDim>
using LoopOf = ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1, TaskDim>;
using Loop = LoopOf<ntoa::kPositionTask>;
using ntoa::app::LoopState;
namespace proto = ntoa::protocol;

// The loop of a position (or pose) task on a bus with the PA10's drives played by hand.
template <int TaskDim = ntoa::kPositionTask>
struct RigOf {
  ntoa::hal::LoopbackBus<2, 64> bus;
  ntoa::test::FakeClock clock{10};                         // each reading advances 10 us: compute time 10 us per cycle
  ntoa::test::RecordingPort controller_port{bus.port(0)};  // what the loop tries to send, before the bus judges it
  ntoa::hal::CanPort& drives = bus.port(1);
  LoopOf<TaskDim> loop{controller_port, clock};
  std::array<proto::E2eProtector, 7> protectors = ntoa::test::joint_state_protectors<7>();
  ntoa::Vector<double, 7> theta;
  ntoa::Vector3<double> target;
  typename LoopOf<TaskDim>::Reference reference{};  // a pose task's cycles track this (with target as its position)
  std::vector<ntoa::hal::CanFrame> seen;            // every frame the controller sent in the last step

  const ntoa::hal::CanFrame* find(std::uint32_t id) const {
    for (const auto& f : seen)
      if (f.id == id) return &f;
    return nullptr;
  }

  explicit RigOf(const ntoa::app::LoopConfig& config = {}) {
    theta << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(ntoa::pa10_model<double>(), theta, pose);
    target = pose.end_effector_m() + ntoa::Vector3<double>(0.001, 0, 0);
    ntoa::ObstacleSet<double, 1> obstacles;
    CHECK_TRUE(loop.configure(ntoa::pa10_model<double>(), ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0}),
                              obstacles, config) == ntoa::ConfigStatus::ok);
  }

  void send_state(int joint, bool corrupt = false, int age = 0) {
    std::uint8_t p[proto::kJointStateBytes];
    proto::encode_joint_state({std::llround(std::ldexp(theta(joint - 1), proto::kPositionFractionBits)), 0}, p);
    // The drive's counter is the SYNC cycle it answers (the loop's cycle count while a cycle runs).
    protectors[static_cast<std::size_t>(joint - 1)].protect(
        p, sizeof p, static_cast<std::uint8_t>((loop.cycles() - static_cast<std::uint64_t>(age)) & 0x0Fu));
    if (corrupt) p[3] ^= 0x04;
    drives.send(ntoa::hal::make_frame(static_cast<std::uint32_t>(0x180 + joint), p, sizeof p, true));
  }

  // One cycle: the drives answer (all but `silent`), the controller runs; returns the decoded command.
  proto::JointCommandWire step(int silent = 0) {
    loop.begin_cycle();
    for (int j = 1; j <= 7; ++j) {
      if (j != silent) send_state(j);
    }
    if constexpr (TaskDim == ntoa::kPoseTask) {
      reference.position_m = target;
      loop.finish_cycle(reference, 1e-3);
    } else {
      loop.finish_cycle(target, ntoa::Vector3<double>::Zero(), 1e-3);
    }
    proto::JointCommandWire cmd{};
    ntoa::hal::CanFrame f;
    seen.clear();
    while (drives.receive(f) == ntoa::hal::CanStatus::ok) {
      seen.push_back(f);
      if (f.id == proto::kJointCommandId) {
        std::uint8_t p[proto::kJointCommandBytes];
        for (std::size_t i = 0; i < sizeof p; ++i) p[i] = f.data[i];
        cmd = proto::decode_joint_command(p);
      }
    }
    return cmd;
  }
};

using Rig = RigOf<>;

inline bool all_zero(const proto::JointCommandWire& c) {
  for (int j = 0; j < 7; ++j)
    if (c.velocity_q28[j] != 0) return false;
  return true;
}

}  // namespace ntoa::test::loop_rig
