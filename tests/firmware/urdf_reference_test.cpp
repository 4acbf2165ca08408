// The built-in robots against KDL chains that Debian's kdl_parser builds from URDF files typed from the
// manufacturers' published joint origins (tests/support/urdf): forward kinematics of the tool frame and the
// geometric Jacobian at 1,000 random configurations, and the joint limits as urdfdom reads them.
#include <string>

#include <urdf_parser/urdf_parser.h>

#include "kdl_compare.hpp"
#include "ntoa/kinematics/iiwa14.hpp"
#include "ntoa/kinematics/pa10.hpp"
#include "ntoa/kinematics/panda.hpp"
#include "ntoa/kinematics/ur5e.hpp"
#include "urdf_peer.hpp"

#include <CppUTest/TestHarness.h>

namespace {

std::string urdf_file(const char* robot) { return std::string(NTOA_SOURCE_DIR) + "/tests/support/urdf/" + robot + ".urdf"; }

// kdl_parser's and urdfdom's first use allocates their logging singletons for the life of the process;
// done once before the tests, so CppUTest's leak check sees only what a test itself keeps.
const bool kParsersWarm = [] {
  ntoa::test::urdf_chain(urdf_file("ur5e"), "base_link", "flange");
  return urdf::parseURDFFile(urdf_file("ur5e")) != nullptr;
}();

template <int Joints, int Links>
void check_against_urdf(const char* robot, const char* tip, const ntoa::RobotModel<double, Joints, Links>& model,
                        std::uint64_t seed) {
  const KDL::Chain chain = ntoa::test::urdf_chain(urdf_file(robot), "base_link", tip);
  const auto e = ntoa::test::compare_tool_frame(model, chain, seed, 1000);
  std::printf("\n  %s vs its URDF (kdl_parser), 1000 configurations: position %.1e m, orientation %.1e rad, Jacobian %.1e",
              robot, e.position_m, e.orientation_rad, e.jacobian);
  CHECK_FALSE(e.solver_failed);
  CHECK(e.position_m < 1e-12);
  CHECK(e.orientation_rad < 1e-12);
  CHECK(e.jacobian < 1e-12);

  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file(robot));
  CHECK_TRUE(urdf != nullptr);
  for (int i = 0; i < Joints; ++i) {
    const auto joint = urdf->getJoint("joint" + std::to_string(i + 1));
    CHECK_TRUE(joint != nullptr && joint->limits != nullptr);
    DOUBLES_EQUAL(joint->limits->lower, model.joint_min_rad(i), 1e-12);
    DOUBLES_EQUAL(joint->limits->upper, model.joint_max_rad(i), 1e-12);
    DOUBLES_EQUAL(joint->limits->velocity, model.joint_velocity_max_radps(i), 1e-12);
  }
}

}  // namespace

TEST_GROUP(UrdfReference){void setup() override { CHECK_TRUE(kParsersWarm); }};

TEST(UrdfReference, Pa10WithItsToolMatchesItsUrdf) { check_against_urdf("pa10", "tool0", ntoa::pa10_model<double>(), 101); }

TEST(UrdfReference, Iiwa14MatchesItsUrdf) { check_against_urdf("iiwa14", "tool0", ntoa::iiwa14_model<double>(), 102); }

TEST(UrdfReference, PandaMatchesItsUrdf) { check_against_urdf("panda", "flange", ntoa::panda_model<double>(), 103); }

TEST(UrdfReference, Ur5eMatchesItsUrdf) { check_against_urdf("ur5e", "flange", ntoa::ur5e_model<double>(), 104); }
