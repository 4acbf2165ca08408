// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/cycle_rig.hpp - the one bus + drives + control-loop rig that every in-process run uses (the
// loopback bus run, the soak, the on-target self-test): the firmware's ControlLoop for a robot model type of
// J joints on node 0 of a loopback bus (tracking the position or the pose task: TaskDim), J drive emulators
// on nodes 1..J, and spare nodes for intruders.
// Allocation-free (the drives live in the rig's own storage), so it runs on the Cortex-M targets too.
//
// One control period, in bus order:
//   start_cycle   the clock reads the cycle's time, the bus ticks (delayed frames arrive), SYNC goes out
//   drives_answer every drive reads the SYNC and answers with its state
//   compute       the loop reads, validates, computes and sends the command (ControlLoop::finish_cycle)
//   drives_read   every drive reads the command
//   advance       the axes move over the period with the commands in force (plus a joint disturbance)
// Runners may act between the phases (an intruder's frames after start_cycle, a timer around compute).
#pragma once

#include <cstdint>
#include <new>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/sim/drive_emulator.hpp"

namespace ntoa::sim {

// A clock the runner sets: simulated time, so an in-process run is deterministic.
class SettableClock final : public hal::Clock {
 public:
  std::uint64_t now_us() const override { return now_us_; }
  void set_us(std::uint64_t t) { now_us_ = t; }

 private:
  std::uint64_t now_us_ = 0;
};

template <typename Model, int MaxObstacles, int Nodes = Model::kJoints + 2, int QueueDepth = 64,
          int TaskDim = kPositionTask>
class CycleRig {
 public:
  static constexpr int kControllerNode = 0;
  static constexpr int kDrives = Model::kJoints;
  static_assert(Nodes >= 1 + kDrives, "the controller and a drive per joint");
  using Scalar = typename Model::scalar_type;
  using Joints = Vector<double, kDrives>;
  using Loop = app::ControlLoop<Model, MaxObstacles, TaskDim, controller_feature::kAll>;
  using Reference = typename Loop::Reference;
  using Bus = hal::LoopbackBus<Nodes, QueueDepth>;

  explicit CycleRig(hal::Clock& clock) : loop_(bus_.port(kControllerNode), clock) {}
  // The loop reads and writes through `controller_port` instead (a tap that wraps bus().port(0), say).
  CycleRig(hal::Clock& clock, hal::CanPort& controller_port) : loop_(controller_port, clock) {}
  CycleRig(const CycleRig&) = delete;
  CycleRig& operator=(const CycleRig&) = delete;
  ~CycleRig() { retire_drives(); }

  Bus& bus() { return bus_; }
  Loop& loop() { return loop_; }
  const Loop& loop() const { return loop_; }
  // Node 1 + kDrives and up: for frames from outside the arm (a babbling node, a forged state).
  hal::CanPort& spare_port(int k) { return bus_.port(1 + kDrives + k); }

  // (Re)creates the drives at theta0 with the given velocity limits, and boots them. Drive j talks
  // through ports[j] when given (a tap that wraps bus().port(1 + j)), else through its bus port.
  void boot_drives(const Joints& theta0_rad, const Joints& velocity_limits_radps, DriveConfig config,
                   hal::CanPort* const* ports = nullptr) {
    retire_drives();
    config.arm_joints = kDrives;
    for (int j = 0; j < kDrives; ++j) {
      config.velocity_limit_radps = velocity_limits_radps(j);
      hal::CanPort& port = ports != nullptr ? *ports[j] : bus_.port(1 + j);
      drives_[j] = new (storage_[j]) DriveEmulator(j + 1, port, theta0_rad(j), config);
      drives_[j]->boot();
    }
  }

  bool has_drives() const { return drives_[0] != nullptr; }
  DriveEmulator& drive(int j) { return *drives_[j]; }
  const DriveEmulator& drive(int j) const { return *drives_[j]; }
  // Where drive j lives: the same slot across boot_drives, for observers that outlive one set of drives.
  DriveEmulator* const* drive_slot(int j) const { return &drives_[j]; }

  void start_cycle() {
    bus_.advance();
    loop_.begin_cycle();
  }
  void drives_answer() { poll_drives(); }
  void compute(const Reference& reference, Scalar h) { loop_.finish_cycle(reference, h); }
  void compute(const Vector3<Scalar>& r_d, const Vector3<Scalar>& r_d_dot, Scalar h) {
    loop_.finish_cycle(r_d, r_d_dot, h);
  }
  void drives_read() { poll_drives(); }
  void advance(double h_s, const Joints& disturbance_radps) {
    for (int j = 0; j < kDrives; ++j) drives_[j]->advance(h_s, disturbance_radps(j));
  }

  // One whole period without anything between the phases.
  void cycle(const Reference& reference, Scalar h) {
    start_cycle();
    drives_answer();
    compute(reference, h);
    drives_read();
  }

  Joints positions_rad() const {
    Joints theta;
    for (int j = 0; j < kDrives; ++j) theta(j) = drives_[j]->position_rad();
    return theta;
  }

 private:
  void poll_drives() {
    for (DriveEmulator* d : drives_) d->poll();
  }
  void retire_drives() {
    for (DriveEmulator*& d : drives_) {
      if (d != nullptr) d->~DriveEmulator();
      d = nullptr;
    }
  }

  Bus bus_;
  Loop loop_;
  alignas(DriveEmulator) unsigned char storage_[kDrives][sizeof(DriveEmulator)];
  DriveEmulator* drives_[kDrives] = {};
};

}  // namespace ntoa::sim
