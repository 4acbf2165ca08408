// The names of enumerators (enum_names.hpp): every enumerator of every named enum, in firmware and in the
// simulator, has its own name, a name parses back to its enumerator, and a value outside the table reads
// "unknown". The enumerator counts are typed here a second time: a table that loses or gains a name fails.
#include <set>
#include <string>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/scalar/scalar_kind.hpp"
#include "ntoa/sim/simulator.hpp"

#include <CppUTest/TestHarness.h>

namespace {

template <typename Enum, std::size_t N>
void check_names(const std::array<const char*, N>& names, int enumerators) {
  LONGS_EQUAL(enumerators, static_cast<long>(N));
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
  check_names<app::LoopState>(app::kLoopStateNames, 5);
  check_names<app::FaultReason>(app::kFaultReasonNames, 8);
  check_names<app::Reject>(app::kRejectNames, static_cast<int>(app::Reject::count));
  check_names<app::CellReject>(app::kCellRejectNames, static_cast<int>(app::CellReject::count));
  check_names<app::CellVerdict>(app::kCellVerdictNames, 5);
  check_names<protocol::E2eStatus>(protocol::kE2eStatusNames, 6);
  check_names<SvdStatus>(kSvdStatusNames, 3);
  check_names<SchemeKind>(kSchemeKindNames, 3);
  check_names<StepStatus>(kStepStatusNames, 4);
  check_names<ConfigStatus>(kConfigStatusNames, 6);
  check_names<StepCondition>(kStepConditionNames, 13);
  check_names<ObstacleKind>(kObstacleKindNames, 5);
  check_names<app::LoopConfigField>(app::kLoopConfigFieldNames, 11);
  check_names<ScalarKind>(kScalarKindNames, 3);
  check_names<sim::Mode>(sim::kModeNames, 2);
  check_names<sim::JointLimits>(sim::kJointLimitsNames, 3);
  check_names<sim::Bus>(sim::kBusNames, 3);
  check_names<sim::NoiseKind>(sim::kNoiseKindNames, 4);
  check_names<sim::Outcome>(sim::kOutcomeNames, 6);
  STRCMP_EQUAL("lee-buss", to_string(SchemeKind::lee_buss));
  STRCMP_EQUAL("time-varying", to_string(sim::NoiseKind::time_varying));
  STRCMP_EQUAL("safety_violation", to_string(sim::Outcome::safety_violation));
  STRCMP_EQUAL("safe_stop", to_string(app::LoopState::safe_stop));
}
