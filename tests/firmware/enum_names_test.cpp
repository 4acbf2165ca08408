// SPDX-License-Identifier: Apache-2.0
// The names of enumerators (enum_names.hpp): every enumerator of every named enum, in firmware and in the
// simulator, has its own name, a name parses back to its enumerator, and a value outside the table reads
// "unknown". Each table is an EnumNames<Enum>, sized by the enum's count sentinel, and a static_assert beside it
// refuses a missing name at compile time; this test takes the table by that type, so one of another size
// does not compile here either.
#include <set>
#include <string>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/scalar/scalar_kind.hpp"
#include "ntoa/sim/simulator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

template <typename Enum>
void check_names(const ntoa::EnumNames<Enum>& names) {
  constexpr std::size_t N = static_cast<std::size_t>(Enum::count);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < N; ++i) {
    const auto value = static_cast<Enum>(i);
    const std::string name = to_string(value);
    CHECK(name != "unknown");
    CHECK_TRUE(seen.insert(name).second);
    Enum back{};
    CHECK_TRUE(ntoa::enum_from_name(name.c_str(), names, back));
    CHECK_TRUE(back == value);
  }
  STRCMP_EQUAL("unknown", to_string(static_cast<Enum>(N)));
  Enum ignored{};
  CHECK_FALSE(ntoa::enum_from_name("no such name", names, ignored));
}

}  // namespace

TEST_GROUP(EnumNames){};

TEST(EnumNames, EveryEnumeratorHasItsOwnNameThatParsesBack) {
  using namespace ntoa;
  check_names<app::LoopState>(app::kLoopStateNames);
  check_names<app::FaultReason>(app::kFaultReasonNames);
  check_names<app::Reject>(app::kRejectNames);
  check_names<app::CellReject>(app::kCellRejectNames);
  check_names<app::CellVerdict>(app::kCellVerdictNames);
  check_names<protocol::E2eStatus>(protocol::kE2eStatusNames);
  check_names<SvdStatus>(kSvdStatusNames);
  check_names<SchemeKind>(kSchemeKindNames);
  check_names<StepStatus>(kStepStatusNames);
  check_names<ConfigStatus>(kConfigStatusNames);
  check_names<StepCondition>(kStepConditionNames);
  check_names<ObstacleKind>(kObstacleKindNames);
  check_names<app::LoopConfigField>(app::kLoopConfigFieldNames);
  check_names<ScalarKind>(kScalarKindNames);
  check_names<sim::Mode>(sim::kModeNames);
  check_names<sim::JointLimits>(sim::kJointLimitsNames);
  check_names<sim::Bus>(sim::kBusNames);
  check_names<sim::NoiseKind>(sim::kNoiseKindNames);
  check_names<sim::Outcome>(sim::kOutcomeNames);
  check_names<ParamsField>(kParamsFieldNames);
  check_names<AvoidanceMode>(kAvoidanceModeNames);
  check_names<QpStatus>(kQpStatusNames);
  check_names<DhConvention>(kDhConventionNames);
  check_names<SetpointReject>(kSetpointRejectNames);
  check_names<sim::FaultStreams>(sim::kFaultStreamsNames);
  STRCMP_EQUAL("lee-buss", to_string(SchemeKind::lee_buss));
  STRCMP_EQUAL("time-varying", to_string(sim::NoiseKind::time_varying));
  STRCMP_EQUAL("safety_violation", to_string(sim::Outcome::safety_violation));
  STRCMP_EQUAL("safe_stop", to_string(app::LoopState::safe_stop));
}
