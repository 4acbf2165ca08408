// SPDX-License-Identifier: Apache-2.0
// The built-in robots against KDL chains that Debian's kdl_parser builds from URDF files typed from the
// manufacturers' published joint origins (tests/support/urdf): forward kinematics of the tool frame and the
// geometric Jacobian at 1,000 random configurations, and the joint limits as urdfdom reads them. Then the
// same for the headers ntoa-robot imported from those files at build time (and from a wall-mounted arm
// that no DH table describes): the whole path URDF -> DH rows -> constexpr spec -> model.
#include <string>

#include <urdf_parser/urdf_parser.h>

#include "kdl_compare.hpp"
#include "ntoa/imported/iiwa14.hpp"
#include "ntoa/imported/pa10.hpp"
#include "ntoa/imported/panda.hpp"
#include "ntoa/imported/ur5e.hpp"
#include "ntoa/imported/wall_arm.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/robots/ur5e.hpp"
#include "urdf_peer.hpp"

#include <CppUTest/TestHarness.h>

namespace {

std::string urdf_file(const char* robot) {
  return std::string(NTOA_SOURCE_DIR) + "/tests/support/urdf/" + robot + ".urdf";
}

// kdl_parser's and urdfdom's first use allocates their logging singletons for the life of the process;
// done once before the tests, so CppUTest's leak check sees only what a test itself keeps.
const bool kParsersWarm = [] {
  ntoa::test::urdf_chain(urdf_file("ur5e"), "base_link_inertia", "wrist_3_tip");
  return urdf::parseURDFFile(urdf_file("ur5e")) != nullptr;
}();

template <int Joints, int Links, unsigned Features>
void check_against_urdf(const char* robot, const char* tip,
                        const ntoa::RobotModel<double, Joints, Links, Features>& model, std::uint64_t seed,
                        const char* base = "base_link") {
  CHECK_TRUE(model.is_valid());
  const KDL::Chain chain = ntoa::test::urdf_chain(urdf_file(robot), base, tip);
  const auto e = ntoa::test::compare_tool_frame(model, chain, seed, 1000);
  std::printf(
      "\n  %s vs its URDF (kdl_parser), 1000 configurations: position %.1e m, orientation %.1e rad, Jacobian %.1e",
      robot, e.position_m, e.orientation_rad, e.jacobian);
  CHECK_FALSE(e.solver_failed);
  CHECK(e.position_m < 1e-12);
  CHECK(e.orientation_rad < 1e-12);
  CHECK(e.jacobian < 1e-12);

  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file(robot));
  CHECK_TRUE(urdf != nullptr);
  int i = 0;
  for (const auto& segment : chain.segments) {
    if (segment.getJoint().getType() == KDL::Joint::None) continue;
    const auto joint = urdf->getJoint(segment.getJoint().getName());
    CHECK_TRUE(joint != nullptr && joint->limits != nullptr);
    DOUBLES_EQUAL(joint->limits->lower, model.joint_min_rad(i), 1e-12);
    DOUBLES_EQUAL(joint->limits->upper, model.joint_max_rad(i), 1e-12);
    DOUBLES_EQUAL(joint->limits->velocity, model.joint_velocity_max_radps(i), 1e-12);
    ++i;
  }
  CHECK_EQUAL(Joints, i);
}

}  // namespace

TEST_GROUP(UrdfReference){void setup() override{CHECK_TRUE(kParsersWarm);
}
}
;

TEST(UrdfReference, Pa10WithItsToolMatchesItsUrdf) {
  check_against_urdf("pa10", "tool0", ntoa::pa10_model<double>(), 101);
}

TEST(UrdfReference, Iiwa14MatchesItsUrdf) { check_against_urdf("iiwa14", "tool0", ntoa::iiwa14_model<double>(), 102); }

TEST(UrdfReference, PandaMatchesItsUrdf) { check_against_urdf("panda", "flange", ntoa::panda_model<double>(), 103); }

TEST(UrdfReference, Ur5eMatchesItsUrdf) {
  check_against_urdf("ur5e", "wrist_3_tip", ntoa::ur5e_model<double>(), 104, "base_link_inertia");
}

TEST(UrdfReference, ImportedPa10MatchesItsUrdf) {
  check_against_urdf("pa10", "tool0", ntoa::robots::pa10_model<double>(), 111);
}

TEST(UrdfReference, ImportedIiwa14MatchesItsUrdf) {
  check_against_urdf("iiwa14", "tool0", ntoa::robots::iiwa14_model<double>(), 112);
}

TEST(UrdfReference, ImportedPandaMatchesItsUrdf) {
  check_against_urdf("panda", "flange", ntoa::robots::panda_model<double>(), 113);
}

TEST(UrdfReference, ImportedUr5eMatchesItsUrdf) {
  check_against_urdf("ur5e", "wrist_3_tip", ntoa::robots::ur5e_model<double>(), 114, "base_link_inertia");
}

TEST(UrdfReference, ImportedWallMountedArmMatchesItsUrdf) {
  check_against_urdf("wall_arm", "gripper", ntoa::robots::wall_arm_model<double>(), 115, "world");
  CHECK_TRUE(ntoa::robots::wall_arm_model<double>().base.rotates());  // its first axis is not the world's z
}
