// SPDX-License-Identifier: Apache-2.0
// A user's firmware, built against the installed package only (ntoa::firmware and ntoa::hal): the README's
// example (the text between the snippet markers is the README's, checked by docs.ReadmeSnippet), then the control-loop application for 1,000 cycles at 1 kHz with a CAN port, a clock
// and seven joint drives that this program writes itself. The drives answer each SYNC with their position
// (E2E-protected, the SYNC's counter) and integrate the commanded velocity; the loop must go OPERATIONAL,
// command every cycle and bring the tool to within 1 mm of a target 5 mm away.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/ntoa.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

namespace {

namespace hal = ntoa::hal;
namespace proto = ntoa::protocol;

// One end of an in-memory cable: what it sends lands in its peer's inbox.
class QueuePort final : public hal::CanPort {
 public:
  QueuePort* peer = nullptr;
  std::deque<hal::CanFrame> inbox;
  hal::CanStatus send(const hal::CanFrame& f) override {
    if (!f.is_valid()) return hal::CanStatus::invalid_frame;
    peer->inbox.push_back(f);
    return hal::CanStatus::ok;
  }
  hal::CanStatus receive(hal::CanFrame& f) override {
    if (inbox.empty()) return hal::CanStatus::would_block;
    f = inbox.front();
    inbox.pop_front();
    return hal::CanStatus::ok;
  }
  hal::BusState bus_state() const override { return hal::BusState::error_active; }
};

class ManualClock final : public hal::Clock {
 public:
  std::uint64_t now_us() const override { return t_us; }
  std::uint64_t t_us = 0;
};

// Seven velocity-controlled joints behind one port.
class Drives {
 public:
  Drives(QueuePort& port, const ntoa::Vector<double, 7>& theta) : port_(port), theta_(theta) {}

  // Reads what the controller sent; answers a SYNC with every joint's state.
  void serve(double h) {
    hal::CanFrame f;
    while (port_.receive(f) == hal::CanStatus::ok) {
      if (f.id == proto::kJointCommandId) apply(f, h);
      if (f.id == proto::kSyncId) answer(static_cast<std::uint8_t>(f.data[1] & 0x0Fu));
    }
  }
  const ntoa::Vector<double, 7>& theta() const { return theta_; }
  long commands() const { return commands_; }

 private:
  void apply(const hal::CanFrame& f, double h) {
    std::uint8_t p[proto::kJointCommandBytes];
    for (std::size_t i = 0; i < sizeof p; ++i) p[i] = f.data[i];
    const proto::JointCommandWire c = proto::decode_joint_command(p);
    for (int j = 0; j < 7; ++j) theta_(j) += h * std::ldexp(c.velocity_q28[j], -proto::kCommandFractionBits);
    ++commands_;
  }
  void answer(std::uint8_t counter) {
    for (int j = 0; j < 7; ++j) {
      std::uint8_t p[proto::kJointStateBytes];
      proto::encode_joint_state({std::llround(std::ldexp(theta_(j), proto::kPositionFractionBits)), 0}, p);
      proto::E2eProtector(static_cast<std::uint16_t>(proto::kJointStateBase + 1 + j)).protect(p, sizeof p, counter);
      port_.send(hal::make_frame(static_cast<std::uint32_t>(proto::kJointStateBase + 1 + j), p, sizeof p, true));
    }
  }
  QueuePort& port_;
  ntoa::Vector<double, 7> theta_;
  long commands_ = 0;
};

// README snippet begin
#include "ntoa/ntoa.hpp"

// The Panda follows the paper's circle past a sphere in the damper mode, at 1 kHz, with ideal drives.
int follow_circle(double& closest_m) {
  using Arm = ntoa::PandaModel<double>;  // a built-in robot (ntoa/robots/) or a header ntoa-robot wrote
  const Arm arm = ntoa::panda_model<double>();
  ntoa::NtoaController<Arm, 1, ntoa::kPositionTask, ntoa::controller_feature::kAll> controller;
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::sphere({0.30, 0.12, 0.50}, 0.05));
  const auto params = ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, ntoa::EscapeProfile<double>::paper())
                          .with_damper();  // without it: the paper's escape velocity
  if (controller.configure(arm, params, obstacles) != ntoa::ConfigStatus::ok) return 1;

  ntoa::Vector<double, 7> theta;
  theta << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  const ntoa::CirclePath path{ntoa::tool_position_m(arm, theta)};  // 0.2 m radius, 10 s, from the tool
  const double h = 1e-3;
  closest_m = 1.0;
  for (int k = 0; k <= 10000; ++k) {
    const ntoa::StepInput<double, 7> in{theta, path.position_m(k * h), path.velocity_mps(k * h)};
    const auto r = controller.step(in, h);
    if (r.status == ntoa::StepStatus::unsafe || r.status == ntoa::StepStatus::invalid_input) return 1;  // stop
    if (r.has_obstacle()) closest_m = std::min(closest_m, r.min_distance_m);  // the nearest link's clearance
    theta += h * r.qd_radps;  // ok or limited: within the joint-velocity limits, send it to the drives
  }
  return 0;
}
// README snippet end

int one_step() {
  double closest_m = 0;
  if (follow_circle(closest_m) != 0) return 1;
  std::printf("damper mode: the Panda's circle past a sphere, closest %.4f m\n", closest_m);
  // The damper's safe distance is 0.05 m; the sphere lies within its influence on the circle's way.
  return closest_m >= 0.05 - 1e-3 && closest_m < 0.1 ? 0 : 1;
}

ntoa::Vector3<double> tool_tip(const ntoa::Vector<double, 7>& theta) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::pa10_model<double>(), theta, pose);
  return pose.end_effector_m();
}

int thousand_cycles() {
  QueuePort controller_end, drive_end;
  controller_end.peer = &drive_end;
  drive_end.peer = &controller_end;
  ManualClock clock;
  ntoa::Vector<double, 7> theta0;
  theta0 << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
  Drives drives(drive_end, theta0);
  ntoa::app::ControlLoop<ntoa::Pa10Model<double>, 1> loop(controller_end, clock);
  const ntoa::ObstacleSet<double, 1> no_obstacle;
  const auto params = ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, {0.20, 0.05, 2.0});
  if (loop.configure(ntoa::pa10_model<double>(), params, no_obstacle, ntoa::app::LoopConfig{}) !=
      ntoa::ConfigStatus::ok)
    return 1;
  const ntoa::Vector3<double> target = tool_tip(theta0) + ntoa::Vector3<double>(0.005, 0, 0);
  const double h = 1e-3;
  for (int k = 0; k < 1000; ++k) {
    clock.t_us = static_cast<std::uint64_t>(k) * 1000u;
    loop.begin_cycle();
    drives.serve(h);  // the previous command moves the joints, then the drives answer this SYNC
    loop.finish_cycle(target, ntoa::Vector3<double>::Zero(), h);
  }
  drives.serve(h);
  const double error = (tool_tip(drives.theta()) - target).norm();
  std::printf("control loop: %s after %llu cycles, %ld commands, %u frames rejected, |e| = %.2e m\n",
              ntoa::app::to_string(loop.state()), static_cast<unsigned long long>(loop.cycles()), drives.commands(),
              loop.rejected_total(), error);
  const bool ok = loop.state() == ntoa::app::LoopState::operational && drives.commands() == 1000 &&
                  loop.rejected_total() == 0 && error < 1e-3;
  return ok ? 0 : 1;
}

}  // namespace

int main() { return one_step() != 0 || thousand_cycles() != 0 ? 1 : 0; }
