// A user's firmware, built against the installed package only (ntoa::firmware and ntoa::hal): the README's
// one-step example, then the control-loop application for 1,000 cycles at 1 kHz with a CAN port, a clock
// and seven joint drives that this program writes itself. The drives answer each SYNC with their position
// (E2E-protected, the SYNC's counter) and integrate the commanded velocity; the loop must go OPERATIONAL,
// command every cycle and bring the tool to within 1 mm of a target 5 mm away.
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

int one_step() {
  ntoa::NtoaController<ntoa::Pa10Model<double>, 1> controller;
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point({-0.29, -0.06, 0.72}));
  const auto params = ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, {0.20, 0.05, 2.0});
  if (controller.configure(ntoa::pa10_model<double>(), params, obstacles) != ntoa::ConfigStatus::ok) return 1;
  ntoa::StepInput<double, 7> in;
  in.theta_rad << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
  in.desired_position_m << -0.3, -0.05, 1.0;
  in.desired_velocity_mps.setZero();
  const auto result = controller.step(in, 1e-3);
  const bool saturated = result.has(ntoa::StepCondition::velocity_saturated);
  std::printf("status %s%s, |qd| = %.4f rad/s, d_m = %.3f m\n", ntoa::to_string(result.status),
              saturated ? " (velocity_saturated)" : "", result.qd_radps.norm(), result.min_distance_m);
  // A target 0.3 m away at kP = 10 asks for more than the joints allow: a saturated command to send.
  return result.status == ntoa::StepStatus::limited && saturated && ntoa::all_finite(result.qd_radps) ? 0 : 1;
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
  if (loop.configure(ntoa::pa10_model<double>(), params, no_obstacle, ntoa::app::LoopConfig{}) != ntoa::ConfigStatus::ok) return 1;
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
  const bool ok = loop.state() == ntoa::app::LoopState::operational && drives.commands() == 1000 && loop.rejected_total() == 0 &&
                  error < 1e-3;
  return ok ? 0 : 1;
}

}  // namespace

int main() { return one_step() != 0 || thousand_cycles() != 0 ? 1 : 0; }
