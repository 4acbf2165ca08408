// SPDX-License-Identifier: Apache-2.0
// The escape profile of the paper at and around d1 and d2, the escape direction (away from the obstacle),
// and the critical points of the PA10 links.
#include <cmath>
#include <limits>

#include "ntoa/avoidance/escape_velocity.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/scalar/fixed_math.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {
const ntoa::EscapeProfile<double> kProfile{0.20, 0.05, 2.0};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

TEST_GROUP(EscapeVelocity){};

TEST(EscapeVelocity, ProfileAtAndAroundTheThresholds) {
  DOUBLES_EQUAL(0.0, ntoa::escape_speed(kProfile, 0.25), 0.0);
  DOUBLES_EQUAL(0.0, ntoa::escape_speed(kProfile, 0.20 + 1e-12), 0.0);
  DOUBLES_EQUAL(0.0, ntoa::escape_speed(kProfile, 0.20), 1e-15);  // cos(pi) + 1 = 0: continuous at d1
  CHECK(ntoa::escape_speed(kProfile, 0.20 - 1e-3) > 0.0);
  DOUBLES_EQUAL(1.0, ntoa::escape_speed(kProfile, 0.125), 1e-15);        // midway: v0 / 2
  DOUBLES_EQUAL(2.0, ntoa::escape_speed(kProfile, 0.05), 0.0);           // d2: v0
  DOUBLES_EQUAL(2.0, ntoa::escape_speed(kProfile, 0.05 + 1e-9), 1e-12);  // continuous at d2
  DOUBLES_EQUAL(2.0, ntoa::escape_speed(kProfile, 0.0), 0.0);            // capped at v0 inside d2
  // The formula itself at an arbitrary interior distance.
  const double d = 0.08;
  DOUBLES_EQUAL(1.0 * (std::cos(kPi * (d - 0.05) / 0.15) + 1.0), ntoa::escape_speed(kProfile, d), 1e-15);
  // Non-increasing in d over the whole range.
  double previous = ntoa::escape_speed(kProfile, 0.0);
  for (int i = 1; i <= 3000; ++i) {
    const double s = ntoa::escape_speed(kProfile, i * 1e-4);
    CHECK(s <= previous + 1e-15);
    previous = s;
  }
}

TEST(EscapeVelocity, ProfileValidation) {
  CHECK_TRUE(kProfile.is_valid());
  CHECK_FALSE((ntoa::EscapeProfile<double>{0.05, 0.20, 2.0}.is_valid()));  // d1 < d2
  CHECK_FALSE((ntoa::EscapeProfile<double>{0.2, -0.1, 2.0}.is_valid()));   // negative d2
  CHECK_FALSE((ntoa::EscapeProfile<double>{0.2, 0.05, -1.0}.is_valid()));  // negative v0
  CHECK_FALSE((ntoa::EscapeProfile<double>{std::nan(""), 0.05, 1.0}.is_valid()));
}

// Moving the joints along qd_C increases the distance of every active critical point's link: the
// escape pushes away from the obstacle (d/dt d_ij = u_ij . J_Ci qd_C and J_Ci^T u_ij is qd_C's own term).
TEST(EscapeVelocity, EscapeIncreasesTheDistance) {
  const auto model = ntoa::pa10_model<double>();
  ntoa::test::Random rng(41);
  int tested = 0;
  for (int n = 0; n < 2000 && tested < 300; ++n) {
    const ntoa::Vector<double, 7> q = rng.joints_within(model);
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, q, pose);
    // A point obstacle 0.03 .. 0.15 m from a random point of the forearm.
    const auto forearm = ntoa::link_segment_in_world(pose, model.links[2]);
    const ntoa::Vector3<double> c = forearm.a_m + rng.uniform(0.2, 0.8) * (forearm.b_m - forearm.a_m);
    ntoa::Vector3<double> dir = ntoa::Vector3<double>(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    dir -= dir.dot((forearm.b_m - forearm.a_m).normalized()) * (forearm.b_m - forearm.a_m).normalized();
    ntoa::ObstacleSet<double, 1> obstacles;
    obstacles.add(ntoa::Obstacle<double>::point(c + rng.uniform(0.03, 0.15) * dir.normalized()));
    ntoa::CriticalPointSet<double, 4, 1> critical;
    ntoa::find_critical_points(model, pose, obstacles, critical);
    if (critical.points[2].distance_m > 0.2) continue;
    const auto escape = ntoa::escape_velocity(model, pose, critical, kProfile);
    CHECK(escape.active >= 1);
    ntoa::ChainPose<double, 7> moved;
    ntoa::forward_kinematics(model, ntoa::Vector<double, 7>(q + 1e-5 * escape.qd_radps), moved);
    ntoa::CriticalPointSet<double, 4, 1> after;
    ntoa::find_critical_points(model, moved, obstacles, after);
    // With one active point its distance grows. With several, the escape velocities add up and the
    // nearest point (the largest escape speed) gains while a farther one may lose a little: seen on
    // aarch64, forearm 0.144017 -> 0.144016927 m while the tool link went 0.069912 -> 0.069919 m.
    const auto nearest = static_cast<std::size_t>(critical.nearest);
    if (escape.active == 1) CHECK(after.points[2].distance_m > critical.points[2].distance_m);
    CHECK(after.points[nearest].distance_m > critical.points[nearest].distance_m);
    ++tested;
  }
  CHECK(tested >= 100);
}

// The contact threshold is the constant sqrt(eps) of each scalar type, folded at compile time.
TEST(EscapeVelocity, ContactDistanceIsTheSquareRootOfEpsilon) {
  const double d = ntoa::contact_distance_m<double>();
  DOUBLES_EQUAL(std::sqrt(std::numeric_limits<double>::epsilon()), d, 2 * std::numeric_limits<double>::epsilon() * d);
  const float f = ntoa::contact_distance_m<float>();
  DOUBLES_EQUAL(std::sqrt(std::numeric_limits<float>::epsilon()), f, 2 * std::numeric_limits<float>::epsilon() * f);
  CHECK_TRUE(ntoa::contact_distance_m<ntoa::Q32>().raw() == (std::int64_t{1} << 16));  // 2^-16 m
}

TEST(EscapeVelocity, ContactIsFlaggedAndFinite) {
  const auto model = ntoa::pa10_model<double>();
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(model, ntoa::Vector<double, 7>(ntoa::Vector<double, 7>::Constant(0.3)), pose);
  const auto upper_arm = ntoa::link_segment_in_world(pose, model.links[1]);
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point(0.5 * (upper_arm.a_m + upper_arm.b_m)));  // on the link
  ntoa::CriticalPointSet<double, 4, 1> critical;
  ntoa::find_critical_points(model, pose, obstacles, critical);
  LONGS_EQUAL(1, critical.nearest);
  const auto escape = ntoa::escape_velocity(model, pose, critical, kProfile);
  CHECK_TRUE(escape.contact);
  CHECK_TRUE(ntoa::all_finite(escape.qd_radps));
}

// A model type of larger link capacity with only its first links in use (a robot described at run time):
// the spare links, placed right at the obstacle, take no part in the critical points or the escape.
TEST(EscapeVelocity, OnlyTheLinksInUseHaveCriticalPoints) {
  const ntoa::RobotModel<double, 7, 4> pa10 = ntoa::pa10_model<double>();
  ntoa::RobotModel<double, 7, 6> spare = ntoa::with_link_capacity<6>(pa10);
  LONGS_EQUAL(4, spare.link_count());
  const ntoa::Vector<double, 7> q = ntoa::Vector<double, 7>::Constant(0.3);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(pa10, q, pose);
  const ntoa::Vector3<double> obstacle = pose.end_effector_m() + ntoa::Vector3<double>(0.12, 0, 0);
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point(obstacle));
  for (std::size_t l = 4; l < 6; ++l) {
    const ntoa::Vector3<double> at = pose.frame_rotation(7).transpose() * (obstacle - pose.frame_origin_m(7));
    spare.links[l] = {7, ntoa::LinkSegment<double>::kSameBody, at + ntoa::Vector3<double>(0.01, 0, 0), at, 0.0};
  }
  CHECK_TRUE(spare.is_valid());
  ntoa::CriticalPointSet<double, 4, 1> reference;
  ntoa::find_critical_points(pa10, pose, obstacles, reference);
  ntoa::CriticalPointSet<double, 6, 1> critical;
  ntoa::find_critical_points(spare, pose, obstacles, critical);
  LONGS_EQUAL(4, critical.count);
  LONGS_EQUAL(reference.nearest, critical.nearest);
  DOUBLES_EQUAL(reference.min_distance_m(), critical.min_distance_m(), 0.0);
  const auto escape = ntoa::escape_velocity(spare, pose, critical, kProfile);
  CHECK(escape.qd_radps.isApprox(ntoa::escape_velocity(pa10, pose, reference, kProfile).qd_radps, 0.0));
  spare.used_links.n = 7;  // beyond the capacity
  CHECK_FALSE(spare.is_valid());
}
