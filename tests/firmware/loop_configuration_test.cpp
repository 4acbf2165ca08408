// SPDX-License-Identifier: Apache-2.0
// The control loop's configure(): every LoopConfig field checked before anything changes, a refusal naming the
// field, and the periods refused because the bus cannot carry the arm's message table or the damper mode would
// overshoot at them.
#include <cmath>
#include <cstdio>

#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/cell/arm.hpp"
#include "ntoa/cell/arm_instances.hpp"
#include "loop_rig.hpp"

using namespace ntoa::test::loop_rig;

TEST_GROUP(LoopConfiguration){};

TEST(LoopConfiguration, ThePositionMarginIsCheckedOnItsBits) {
  for (double ok : {0.0, -0.0, 1e-300, 0.1, M_PI}) CHECK_TRUE(ntoa::app::within_zero_to_pi(ok));
  for (double bad : {-1e-300, -0.1, std::nextafter(M_PI, 4.0), HUGE_VAL, -HUGE_VAL, std::nan("")}) {
    CHECK_FALSE(ntoa::app::within_zero_to_pi(bad));
  }
}

// configure() checks every LoopConfig field before it changes anything: a refusal names the field, and the
// loop goes on as it was (here OPERATIONAL, commanding).
TEST(LoopConfiguration, ConfigurationIsCheckedFieldByFieldAndARefusalChangesNothing) {
  using ntoa::app::LoopConfig;
  using ntoa::app::LoopConfigField;
  struct Case {
    void (*spoil)(LoopConfig&);
    LoopConfigField field;
  } cases[] = {
      {[](LoopConfig& c) { c.timing.period_us = 0; }, LoopConfigField::period_us},
      {[](LoopConfig& c) { c.timing.budget_us = 0; }, LoopConfigField::budget_us},
      {[](LoopConfig& c) { c.timing.max_consecutive_overruns = 0; }, LoopConfigField::max_consecutive_overruns},
      {[](LoopConfig& c) { c.max_missed_cycles = -1; }, LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.max_missed_cycles = ntoa::app::kMaxMissedCyclesLimit + 1; },
       LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.max_missed_cycles = 16; }, LoopConfigField::max_missed_cycles},
      {[](LoopConfig& c) { c.position_margin_rad = -0.1; }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = std::nan(""); }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = HUGE_VAL; }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.position_margin_rad = std::nextafter(M_PI, 4.0); }, LoopConfigField::position_margin_rad},
      {[](LoopConfig& c) { c.controller_state_every = 0; }, LoopConfigField::controller_state_every},
      {[](LoopConfig& c) { c.controller_state_every = proto::kControllerStateEveryCycles - 1; },
       LoopConfigField::controller_state_every},
      {[](LoopConfig& c) { c.heartbeat_every = 0; }, LoopConfigField::heartbeat_every},
      {[](LoopConfig& c) { c.heartbeat_every = proto::kHeartbeatEveryCycles - 1; }, LoopConfigField::heartbeat_every},
      {[](LoopConfig& c) { c.nmt_start_every = proto::kNmtStartEveryCycles - 1; }, LoopConfigField::nmt_start_every},
      {[](LoopConfig& c) { c.nmt_start_every = -5; }, LoopConfigField::nmt_start_every},
  };
  Rig r;
  r.step();
  CHECK_TRUE(r.loop.state() == LoopState::operational);
  ntoa::ObstacleSet<double, 1> obstacles;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  for (const Case& c : cases) {
    LoopConfig bad;
    c.spoil(bad);
    CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, bad) ==
               ntoa::ConfigStatus::invalid_loop_config);
    STRCMP_EQUAL(to_string(c.field), to_string(r.loop.refused_field()));
    CHECK_TRUE(r.loop.state() == LoopState::operational);
    CHECK_FALSE(all_zero(r.step()));
  }
  LoopConfig widest;
  widest.max_missed_cycles = ntoa::app::kMaxMissedCyclesLimit;
  widest.timing.budget_us = 0xFFFFFFFFu;  // beyond the period: measures, never trips
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, widest) == ntoa::ConfigStatus::ok);
  CHECK_TRUE(r.loop.refused_field() == LoopConfigField::none);
}

// The bus carries the arm's message table within 60 % in the worst case, or the loop is not configured: the
// 7-joint arm down to 992 us, an 8-joint arm (one more state frame, a 48-byte command) not at 1 kHz.
TEST(LoopConfiguration, APeriodTheBusCannotCarryForTheArmIsRefused) {
  using ntoa::app::LoopConfigField;
  ntoa::ObstacleSet<double, 1> obstacles;
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  const proto::BusTiming bus{};
  Rig r;
  ntoa::app::LoopConfig config;
  config.timing.period_us = Loop::kMinPeriodUs - 1;
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, config) ==
             ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(r.loop.refused_field() == LoopConfigField::period_us_bus_load);
  CHECK(proto::worst_bus_load<7>(bus, config.timing.period_us) > proto::kMaxBusLoad);
  config.timing.period_us = Loop::kMinPeriodUs;
  CHECK(proto::worst_bus_load<7>(bus, config.timing.period_us) <= proto::kMaxBusLoad);
  CHECK_TRUE(r.loop.configure(ntoa::pa10_model<double>(), params, obstacles, config) == ntoa::ConfigStatus::ok);

  // An 8-joint arm: the PA10's rows and a wrist roll.
  ntoa::RobotModel<double, 8, 4> eight;
  const auto pa10 = ntoa::RobotModel<double, 7, 4>(ntoa::pa10_model<double>());
  for (int i = 0; i < 7; ++i) {
    eight.dh[static_cast<std::size_t>(i)] = pa10.dh[static_cast<std::size_t>(i)];
    eight.joint_min_rad(i) = pa10.joint_min_rad(i);
    eight.joint_max_rad(i) = pa10.joint_max_rad(i);
  }
  eight.dh[7] = ntoa::dh_joint(0.0, 0.0, 0.05);
  eight.joint_min_rad(7) = -3;
  eight.joint_max_rad(7) = 3;
  eight.joint_velocity_max_radps.setConstant(2);
  eight.joint_acceleration_max_radps2.setConstant(10);
  eight.links = pa10.links;
  ntoa::app::ControlLoop<ntoa::RobotModel<double, 8, 4>, 1> loop8{r.controller_port, r.clock};
  CHECK_TRUE(loop8.configure(eight, params, obstacles, ntoa::app::LoopConfig{}) ==
             ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(loop8.refused_field() == LoopConfigField::period_us_bus_load);
  std::printf("\n  worst-case bus load at 1 kHz: 7 joints %.1f %%, 8 joints %.1f %% (shortest period %u us)",
              100 * proto::worst_bus_load<7>(bus), 100 * proto::worst_bus_load<8>(bus),
              static_cast<unsigned>(loop8.kMinPeriodUs));
  CHECK(proto::worst_bus_load<8>(bus) > proto::kMaxBusLoad);
  config.timing.period_us = loop8.kMinPeriodUs;
  CHECK_TRUE(loop8.configure(eight, params, obstacles, config) == ntoa::ConfigStatus::ok);
}

// The damper mode's premise h xi / (d_i' - d_s) <= 1 (docs/math.md) at the configured period: xi 0.5 m/s over
// d_i' - d_s = 0.15 m allows periods up to 300 ms; a loop with the damper compiled in (the cell's) refuses
// 301 ms and takes 300 ms; the escape mode takes any period.
TEST(LoopConfiguration, ThePeriodTheDamperModeWouldOvershootAtIsRefused) {
  using ntoa::app::LoopConfigField;
  using ArmLoop = ntoa::cell::ArmLoop<double, 7>;
  Rig r;
  ArmLoop loop{r.controller_port, r.clock};
  const ntoa::cell::ArmControllerModel<double, 7> model = ntoa::cell::as_arm_model(ntoa::pa10_model<double>());
  ntoa::ObstacleSet<double, ntoa::cell::kMaxObstacles> obstacles;
  auto params = ntoa::SchemeParams<double>::ntoa(10, 10, 1, {0.2, 0.05, 2.0});
  params.avoidance = ntoa::AvoidanceMode::damper;
  params.damper = {0.5, 0.2, 0.05};
  ntoa::app::LoopConfig config;
  config.timing.period_us = 301000;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::invalid_loop_config);
  CHECK_TRUE(loop.refused_field() == LoopConfigField::period_us_damper);
  config.timing.period_us = 300000;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::ok);
  params.avoidance = ntoa::AvoidanceMode::escape;
  config.timing.period_us = 0xFFFFFFFFu;
  CHECK_TRUE(loop.configure(model, params, obstacles, config) == ntoa::ConfigStatus::ok);
}
