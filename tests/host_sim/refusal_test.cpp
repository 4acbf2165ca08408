// SPDX-License-Identifier: Apache-2.0
// The host side's refusals as values (ntoa/cell/refusal.hpp): each names the option or field to change in
// its own member, apart from the reason, and renders the one line the programs print; an accepted input
// gives no refusal at all.
#include <string>

#include "ntoa/cell/cell_config.hpp"
#include "ntoa/cell/refusal.hpp"
#include "ntoa/ntoa.hpp"
#include "ntoa/sim/config_refusal.hpp"
#include "ntoa/sim/simulator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using ntoa::cell::CellConfig;
using ntoa::cell::MaybeRefusal;
using ntoa::cell::Refusal;

CellConfig paper(const char* name) {
  CellConfig c;
  CHECK_TRUE(ntoa::cell::paper_cell(name, c));
  return c;
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

}  // namespace

TEST_GROUP(Refusals){};

TEST(Refusals, ARateTheArmsMessageTableCannotCarryNamesTheRateOption) {
  const CellConfig point = paper("point");
  const MaybeRefusal fast = point.bus_rate_refusal(10000.0, "--rate");
  CHECK_TRUE(fast.has_value());
  STRCMP_EQUAL("--rate", fast->field.c_str());
  CHECK_TRUE(starts_with(fast->reason, "10000 Hz is faster than the 7-joint arm's message table allows"));
  STRCMP_EQUAL(("--rate: " + fast->reason).c_str(), fast->message().c_str());
  STRCMP_EQUAL("--period", point.bus_rate_refusal(10000.0, "--period")->field.c_str());  // the caller's option
  CHECK_FALSE(point.bus_rate_refusal(1000.0, "--rate").has_value());
}

TEST(Refusals, TheCellsChecksNameTheFieldOfTheScenarioFile) {
  const MaybeRefusal window = paper("window").unreportable_obstacle_refusal();
  CHECK_TRUE(window.has_value());
  STRCMP_EQUAL("obstacles[0]", window->field.c_str());
  CHECK_TRUE(starts_with(window->message(), "obstacles[0]: a window cannot be reported over the bus"));
  CHECK_FALSE(paper("point").unreportable_obstacle_refusal().has_value());

  CellConfig ur5e = paper("point");
  ur5e.robot = "ur5e";
  ur5e.task = ntoa::cell::TaskKind::pose;
  STRCMP_EQUAL("task", ur5e.null_space_refusal(true)->field.c_str());
  CHECK_FALSE(ur5e.null_space_refusal(false).has_value());  // no escape, no null space needed

  CellConfig close = paper("point");
  close.avoidance = ntoa::AvoidanceMode::damper;
  close.damper.safe_m = 5.0;  // farther than the obstacle is at the start
  close.damper.influence_m = 10.0;
  STRCMP_EQUAL("damper.safe_m", close.clearance_refusal()->field.c_str());
  CHECK_FALSE(paper("point").clearance_refusal().has_value());
}

TEST(Refusals, RunLimitsNameThePathsDurationOrTheRate) {
  ntoa::sim::Scenario sc;
  CHECK_TRUE(ntoa::sim::builtin_scenario("point", sc));
  ntoa::sim::RunOptions o;
  CHECK_FALSE(ntoa::sim::check_run_limits(sc, o).has_value());
  o.mode = ntoa::sim::Mode::discrete;
  o.rate_hz = 1e6;
  STRCMP_EQUAL("--rate", ntoa::sim::check_run_limits(sc, o)->field.c_str());
  o.rate_hz = 1000.0;
  o.record_interval_s = 1e-5;  // a million samples: the line says so in its own words
  const MaybeRefusal samples = ntoa::sim::check_run_limits(sc, o);
  STRCMP_EQUAL("path.duration_s", samples->field.c_str());
  CHECK_FALSE(samples->field_leads);
  STRCMP_EQUAL(samples->reason.c_str(), samples->message().c_str());
  sc.path.duration_s = 1000.0;
  STRCMP_EQUAL("path.duration_s: 1000 s exceeds the limit of 600 s",
               ntoa::sim::check_run_limits(sc, o)->message().c_str());
}

TEST(Refusals, AConfigurationRefusalNamesTheSchemeParameter) {
  using Controller = ntoa::NtoaController<ntoa::Pa10Model<double>, 1>;
  auto params = ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, ntoa::EscapeProfile<double>::paper());
  CHECK_FALSE(ntoa::sim::config_refusal<Controller>(ntoa::ConfigStatus::ok, params).has_value());
  params.kp = -1.0;
  const MaybeRefusal kp = ntoa::sim::config_refusal<Controller>(ntoa::ConfigStatus::invalid_params, params);
  STRCMP_EQUAL("kp", kp->field.c_str());
  STRCMP_EQUAL("controller configuration rejected: invalid_params (kp (finite, >= 0))", kp->message().c_str());
  const MaybeRefusal loop =
      ntoa::sim::config_refusal<Controller>(ntoa::ConfigStatus::invalid_loop_config, params, "timing.period_us (...)");
  STRCMP_EQUAL("timing.period_us", loop->field.c_str());
}

TEST(Refusals, ARefusalFoundInsideAnOptionKeepsItsFieldAndLeadsWithThePlace) {
  const Refusal rate{"--rate", "870 Hz is faster"};
  const Refusal in_scene = rate.within("--scenario eight.json");
  STRCMP_EQUAL("--rate", in_scene.field.c_str());
  STRCMP_EQUAL("--scenario eight.json: --rate: 870 Hz is faster", in_scene.message().c_str());
  STRCMP_EQUAL("--inputs bus: --scenario eight.json: --rate: 870 Hz is faster",
               in_scene.within("--inputs bus").message().c_str());
  const Refusal worded = Refusal::in_words("--can", "--bus socketcan needs --can IF");
  STRCMP_EQUAL("--can", worded.field.c_str());
  STRCMP_EQUAL("--bus socketcan needs --can IF", worded.message().c_str());
}
