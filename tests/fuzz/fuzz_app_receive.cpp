// SPDX-License-Identifier: Apache-2.0
// Fuzz target: the firmware app's receive path. A running ControlLoop (double, PA10, the paper's window
// obstacle) and seven drive emulators share a loopback bus with an eighth node that sends whatever the
// input says: arbitrary frames, or joint states with a valid E2E CRC and counter but arbitrary positions
// (random bytes alone would almost never pass the CRC). Checked after every cycle, on the command frame
// the controller put on the bus: finite, within each joint's velocity limit, and zero whenever the
// controller is not OPERATIONAL. An input whose first byte is odd runs the loop on the bus's inputs
// (finish_cycle(cell): app/cell_inputs.hpp), and the attacker also sends TASK_SETPOINT and OBSTACLE_UPDATE
// frames with a valid CRC-16 and arbitrary fields; while the inputs reduce the speed every command stays
// within the fraction of its limit. If its second bit is set too, the loop runs the pose task (m = 6, no
// escape: its scheme's kappa is 0) and each TASK_SETPOINT's orientation fields reach CellInputs' pose
// checks as well.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>

#include "fuzz_check.hpp"
#include "ntoa/app/control_loop.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/sim/drive_emulator.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "fake_clock.hpp"

namespace {

template <int TaskDim>
using LoopOf = ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1, TaskDim>;
using Bus = ntoa::hal::LoopbackBus<9, 64>;
constexpr int kAttacker = 8;
constexpr int kMaxCycles = 48;

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  std::size_t take(std::uint8_t* out, std::size_t n) {
    std::size_t k = 0;
    for (; k < n && at_ < size_; ++k) out[k] = data_[at_++];
    return k;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

void send_arbitrary(Input& in, ntoa::hal::CanPort& port) {
  ntoa::hal::CanFrame f;
  f.id = static_cast<std::uint32_t>((in.byte() | (in.byte() << 8)) & 0x7FF);
  const std::uint8_t length = in.byte();
  f.fd = (length & 0x80u) != 0;
  f.length = static_cast<std::uint8_t>((length & 0x7Fu) % (f.fd ? 65u : 9u));
  in.take(f.data, f.length);
  port.send(f);
}

// A joint state that passes E2E: CRC and the counter of the cycle being answered, arbitrary position.
void send_protected_state(Input& in, ntoa::hal::CanPort& port, std::uint64_t cycle) {
  const int joint = 1 + in.byte() % 7;
  std::uint8_t raw[8] = {};
  in.take(raw, sizeof raw);
  std::int64_t position = 0;
  std::memcpy(&position, raw, sizeof position);
  std::uint8_t payload[ntoa::protocol::kJointStateBytes];
  ntoa::protocol::encode_joint_state({position >> (in.byte() % 40), static_cast<std::int16_t>(raw[7])}, payload);
  ntoa::protocol::E2eProtector(static_cast<std::uint16_t>(ntoa::protocol::kJointStateBase + joint))
      .protect(payload, sizeof payload, static_cast<std::uint8_t>((cycle + in.byte() % 3) & 0x0Fu));
  port.send(ntoa::hal::make_frame(static_cast<std::uint32_t>(ntoa::protocol::kJointStateBase + joint), payload,
                                  sizeof payload, true));
}

// The attacker's port hears the controller too: check every command it sent this cycle.
template <typename Loop>
void check_commands(ntoa::hal::CanPort& port, const Loop& loop, const ntoa::Vector<double, 7>& limit) {
  ntoa::hal::CanFrame f;
  while (port.receive(f) == ntoa::hal::CanStatus::ok) {
    if (f.id != ntoa::protocol::kJointCommandId) continue;
    NTOA_FUZZ_CHECK(f.length == ntoa::protocol::kJointCommandFrameBytes);
    std::uint8_t payload[ntoa::protocol::kJointCommandBytes];
    std::memcpy(payload, f.data, sizeof payload);
    const auto w = ntoa::protocol::decode_joint_command(payload);
    const bool operational = loop.state() == ntoa::app::LoopState::operational;
    for (int j = 0; j < 7; ++j) {
      const double v = std::ldexp(static_cast<double>(w.velocity_q28[j]), -ntoa::protocol::kCommandFractionBits);
      NTOA_FUZZ_CHECK(std::isfinite(loop.last_command()(j)));
      NTOA_FUZZ_CHECK(std::fabs(v) <= limit(j) * (1 + 1e-9) + 1e-8);
      // A loop that latched SAFE_STOP or FAULT this cycle already sent zero in this frame.
      if (!operational) NTOA_FUZZ_CHECK(w.velocity_q28[j] == 0);
    }
  }
}

// A TASK_SETPOINT or OBSTACLE_UPDATE that passes E2E (CRC-16, a counter from the input), arbitrary
// fields, naming this cycle's SYNC or another.
void send_protected_cell_frame(Input& in, ntoa::hal::CanPort& port, std::uint64_t cycle) {
  const bool setpoint = (in.byte() & 1u) != 0;
  const std::uint16_t id = setpoint ? ntoa::protocol::kTaskSetpointId : ntoa::protocol::kObstacleUpdateId;
  std::uint8_t payload[ntoa::protocol::kTaskSetpointBytes] = {};
  const std::size_t length = setpoint ? ntoa::protocol::kTaskSetpointBytes : ntoa::protocol::kObstacleUpdateBytes;
  in.take(payload, length);
  const std::uint8_t sync = in.byte();
  payload[3] = (sync & 0x80u) != 0 ? sync : static_cast<std::uint8_t>(cycle & 0xFFu);
  if (!setpoint) payload[4] &= 0x01u;  // mostly the loop's own slot 0
  ntoa::protocol::E2eLongProtector(id).protect(payload, length, in.byte());
  port.send(ntoa::hal::make_frame(id, payload, length, true));
}

// Short ages, so that 48 cycles see the policy act: perception's slot 0 stale after 10 ms, stopped after 30.
ntoa::app::CellPolicy<double> fuzz_cell_policy() {
  ntoa::app::CellPolicy<double> p;
  p.setpoints = {1.0, 10.0, ntoa::Vector3<double>::Constant(-2.0), ntoa::Vector3<double>::Constant(2.0)};
  p.setpoint_timeout_us = 20000;
  p.obstacle_age_limit_us = 10000;
  p.obstacle_timeout_us = 30000;
  p.perceived_slots = 1;
  return p;
}

// While the inputs reduce the speed, no joint's command exceeds the fraction of its limit.
template <typename Loop>
void check_reduced_speed(const Loop& loop, const ntoa::Vector<double, 7>& limit, double fraction) {
  if (loop.state() != ntoa::app::LoopState::operational || loop.cell_verdict() != ntoa::app::CellVerdict::reduced_speed)
    return;
  for (int j = 0; j < 7; ++j) NTOA_FUZZ_CHECK(std::fabs(loop.last_command()(j)) <= fraction * limit(j) * (1 + 1e-12));
}

// One input's cycles, the loop running the task of dimension TaskDim (the pose task on the bus's inputs only).
template <int TaskDim>
void run_input(const std::uint8_t* data, std::size_t size, bool from_bus) {
  using Loop = LoopOf<TaskDim>;
  static Bus bus;
  bus = Bus{};
  ntoa::test::FakeClock clock;
  Loop loop(bus.port(0), clock);
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::paper_window_obstacle());
  const double kappa = TaskDim == ntoa::kPoseTask ? 0.0 : ntoa::kPaperKappa;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, kappa, ntoa::paper_escape_profile());
  const auto model = ntoa::pa10_model<double>();
  NTOA_FUZZ_CHECK(loop.configure(model, params, obstacles, ntoa::app::LoopConfig{}) == ntoa::ConfigStatus::ok);
  alignas(ntoa::sim::DriveEmulator) static unsigned char storage[7][sizeof(ntoa::sim::DriveEmulator)];
  ntoa::sim::DriveEmulator* drives[7];
  const auto theta0 = ntoa::paper_initial_joints();
  for (int j = 0; j < 7; ++j) {
    ntoa::sim::DriveConfig dc;
    dc.velocity_limit_radps = model.joint_velocity_max_radps(j);
    drives[j] = new (storage[j]) ntoa::sim::DriveEmulator(j + 1, bus.port(1 + j), theta0(j), dc);
    drives[j]->boot();
  }
  ntoa::hal::CanPort& attacker = bus.port(kAttacker);
  Input in(data, size);
  typename Loop::Cell cell(fuzz_cell_policy());
  for (int cycle = 0; cycle < kMaxCycles && !in.empty(); ++cycle) {
    clock.advance(1000);
    bus.advance();
    loop.begin_cycle();
    for (auto* d : drives) d->poll();
    const std::uint8_t op = in.byte();
    for (int k = 0; k < (op & 0x3); ++k) {
      if ((op & 0x4u) != 0)
        send_protected_state(in, attacker, loop.cycles());
      else if (from_bus && (op & 0x40u) != 0)
        send_protected_cell_frame(in, attacker, loop.cycles());
      else
        send_arbitrary(in, attacker);
    }
    if ((op & 0x8u) != 0) drives[op % 7]->set_silent((op & 0x10u) != 0);
    if (from_bus) {
      loop.finish_cycle(cell, 0.001);
      check_reduced_speed(loop, model.joint_velocity_max_radps, cell.reduced_speed_fraction());
    } else if constexpr (TaskDim == ntoa::kPositionTask) {
      loop.finish_cycle(ntoa::paper_circle().position_m(0.0), ntoa::Vector3<double>::Zero(), 0.001);
    }
    check_commands(attacker, loop, model.joint_velocity_max_radps);
    for (auto* d : drives) {
      d->poll();
      d->advance(0.001, 0.0);
    }
  }
  for (auto* d : drives) d->~DriveEmulator();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool from_bus = size > 0 && (data[0] & 1u) != 0;
  if (from_bus && (data[0] & 2u) != 0)
    run_input<ntoa::kPoseTask>(data, size, true);
  else
    run_input<ntoa::kPositionTask>(data, size, from_bus);
  return 0;
}
