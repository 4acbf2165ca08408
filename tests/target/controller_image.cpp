// SPDX-License-Identifier: Apache-2.0
// The controller alone, for the flash / RAM / stack budget: the firmware's ControlLoop for one scalar type
// with the PA10 and one obstacle, linked against a port that drops everything it is given. No drives,
// no simulator: what a user's image would add to its own HAL and main.
#include "ntoa/app/control_loop.hpp"
#include "ntoa/hal/semihosting.hpp"
#include "ntoa/hal/systick_clock.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

namespace {

class NullPort final : public ntoa::hal::CanPort {
 public:
  ntoa::hal::CanStatus send(const ntoa::hal::CanFrame& f) override {
    last_id_ = f.id;
    return ntoa::hal::CanStatus::ok;
  }
  ntoa::hal::CanStatus receive(ntoa::hal::CanFrame&) override { return ntoa::hal::CanStatus::would_block; }
  ntoa::hal::BusState bus_state() const override { return ntoa::hal::BusState::error_active; }
  volatile std::uint32_t last_id_ = 0;
};

using Scalar = NTOA_SCALAR;
NullPort g_port;

}  // namespace

extern "C" int ntoa_app_main() {
  static ntoa::hal::SysTickClock clock(25000000u);
  static ntoa::app::ControlLoop<ntoa::Pa10Model<Scalar>, 1, ntoa::kPositionTask,
                                ntoa::controller_feature::NTOA_CONTROLLER_FEATURES>
      loop(g_port, clock);
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(
      ntoa::Obstacle<Scalar>::point({ntoa::lit<Scalar>(-0.29), ntoa::lit<Scalar>(-0.06), ntoa::lit<Scalar>(0.72)}));
  auto params =
      ntoa::SchemeParams<Scalar>::ntoa(ntoa::lit<Scalar>(10), ntoa::lit<Scalar>(10), ntoa::lit<Scalar>(1),
                                       {ntoa::lit<Scalar>(0.2), ntoa::lit<Scalar>(0.05), ntoa::lit<Scalar>(2)});
  params.keep_joint_limits = decltype(loop)::Controller::kHasJointLimitTerm;
  if (loop.configure(ntoa::pa10_model<Scalar>(), params, obstacles, ntoa::app::LoopConfig{}) != ntoa::ConfigStatus::ok)
    return 1;
  for (int k = 0; k < 10; ++k) {
    loop.begin_cycle();
    loop.finish_cycle(ntoa::Vector3<Scalar>::Zero(), ntoa::Vector3<Scalar>::Zero(), ntoa::lit<Scalar>(0.001));
  }
  ntoa::hal::semihosting_write(loop.state() == ntoa::app::LoopState::waiting_for_drives ? "controller image ran\n"
                                                                                        : "unexpected state\n");
  return loop.state() == ntoa::app::LoopState::waiting_for_drives ? 0 : 1;
}
