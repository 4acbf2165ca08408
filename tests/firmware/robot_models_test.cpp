// SPDX-License-Identifier: Apache-2.0
// Robot descriptions beyond the paper's: standard and modified DH with joint offsets and a tool transform
// against KDL for random 6-, 7- and 8-joint arms; links between frame origins (one body or two) against the
// frame origins and central differences; what a model refuses; the controller on 6-, 7- and 8-joint arms.
#include <cmath>

#include "kdl_compare.hpp"
#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/robots/ur5e.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"

#include <CppUTest/TestHarness.h>

namespace {

// A random arm: link lengths and offsets up to 0.4 m, any twist and offset, a random base and tool.
template <int Joints>
ntoa::RobotModel<double, Joints, 0> random_arm(ntoa::test::Random& rng, ntoa::DhConvention convention) {
  ntoa::RobotModel<double, Joints, 0> m;
  m.convention = convention;
  for (auto& j : m.dh) {
    j = ntoa::dh_joint(rng.uniform(-0.4, 0.4), rng.uniform(-M_PI, M_PI), rng.uniform(-0.4, 0.4),
                       rng.uniform(-M_PI, M_PI));
  }
  m.joint_min_rad.setConstant(-M_PI);
  m.joint_max_rad.setConstant(M_PI);
  m.joint_velocity_max_radps.setConstant(1);
  m.joint_acceleration_max_radps2.setConstant(1);
  for (ntoa::RigidTransform<double>* t : {&m.base, &m.tool}) {
    t->rotation = rng.orthogonal<3>();
    if (t->rotation.determinant() < 0) t->rotation.col(0) *= -1;
    t->position_m = rng.uniform_matrix<3, 1>() * 0.2;
  }
  return m;
}

template <int Joints>
void check_random_arms_against_kdl(ntoa::DhConvention convention, std::uint64_t seed) {
  ntoa::test::Random rng(seed);
  ntoa::test::ToolFrameErrors worst;
  for (int arm = 0; arm < 20; ++arm) {
    const auto model = random_arm<Joints>(rng, convention);
    CHECK_TRUE(model.is_valid());
    const auto e =
        ntoa::test::compare_tool_frame(model, ntoa::test::kdl_chain(model), seed + static_cast<std::uint64_t>(arm), 50);
    CHECK_FALSE(e.solver_failed);
    worst.position_m = ntoa::test::worse(worst.position_m, e.position_m);
    worst.orientation_rad = ntoa::test::worse(worst.orientation_rad, e.orientation_rad);
    worst.jacobian = ntoa::test::worse(worst.jacobian, e.jacobian);
  }
  std::printf(
      "\n  %d joints, %s DH, 20 arms x 50 configurations vs KDL: position %.1e m, orientation %.1e rad, Jacobian %.1e",
      Joints, ntoa::to_string(convention), worst.position_m, worst.orientation_rad, worst.jacobian);
  CHECK(worst.position_m < 1e-12);
  CHECK(worst.orientation_rad < 1e-12);
  CHECK(worst.jacobian < 1e-12);
}

// Where the spec's frame-origin links must lie at q: the frame origins they name.
template <int Joints, int Links>
double worst_frame_link_error(const ntoa::RobotSpec<Joints, Links>& spec, std::uint64_t seed) {
  const auto model = ntoa::model_from_spec<double>(spec);
  ntoa::test::Random rng(seed);
  ntoa::ChainPose<double, Joints> pose;
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    ntoa::forward_kinematics(model, rng.joints_within(model), pose);
    for (int l = 0; l < Links; ++l) {
      const auto& s = spec.links[static_cast<std::size_t>(l)];
      const auto segment = ntoa::link_segment_in_world(pose, model.links[static_cast<std::size_t>(l)]);
      const auto& a = pose.origin_m[static_cast<std::size_t>(s.from_body)];
      const auto& b = pose.origin_m[static_cast<std::size_t>(s.to_body)];
      // Either orientation of the segment is the same capsule.
      worst = ntoa::test::worse(worst, std::min((segment.a_m - a).norm() + (segment.b_m - b).norm(),
                                                (segment.a_m - b).norm() + (segment.b_m - a).norm()));
    }
  }
  return worst;
}

}  // namespace

TEST_GROUP(RobotModels){};

TEST(RobotModels, RandomStandardArmsOf6To8JointsMatchKdl) {
  check_random_arms_against_kdl<6>(ntoa::DhConvention::standard, 61);
  check_random_arms_against_kdl<7>(ntoa::DhConvention::standard, 71);
  check_random_arms_against_kdl<8>(ntoa::DhConvention::standard, 81);
}

TEST(RobotModels, RandomModifiedArmsOf6To8JointsMatchKdl) {
  check_random_arms_against_kdl<6>(ntoa::DhConvention::modified, 62);
  check_random_arms_against_kdl<7>(ntoa::DhConvention::modified, 72);
  check_random_arms_against_kdl<8>(ntoa::DhConvention::modified, 82);
}

TEST(RobotModels, FrameOriginLinksLieBetweenTheirFrameOrigins) {
  const double panda = worst_frame_link_error(ntoa::kPandaSpec, 91);
  const double ur5e = worst_frame_link_error(ntoa::kUr5eSpec, 92);
  std::printf("\n  frame-origin links vs the frame origins: Panda (modified) %.1e m, UR5e (standard) %.1e m", panda,
              ur5e);
  CHECK(panda < 1e-14);
  CHECK(ur5e < 1e-14);
  // Consecutive origins are attached to one body, so their points take a single Jacobian.
  for (const auto& link : ntoa::panda_model<double>().links) CHECK_FALSE(link.spans_two_bodies());
  for (const auto& link : ntoa::ur5e_model<double>().links) CHECK_FALSE(link.spans_two_bodies());
}

namespace {

// The gradient of a two-body link's distance to random points, J_C^T n, against central differences.
template <int Joints>
double worst_two_body_gradient_error(const ntoa::RobotSpec<Joints, 1>& spec, std::uint64_t seed) {
  const auto model = ntoa::model_from_spec<double>(spec);
  CHECK_TRUE(model.links[0].spans_two_bodies());
  ntoa::ObstacleSet<double, 1> obstacles;
  ntoa::test::Random rng(seed);
  const auto distance = [&](const ntoa::Vector<double, Joints>& q, ntoa::CriticalPointSet<double, 1, 1>& cps,
                            ntoa::ChainPose<double, Joints>& pose) {
    ntoa::forward_kinematics(model, q, pose);
    ntoa::find_critical_points(model, pose, obstacles, cps);
    return cps.points[0].axis_distance_m;
  };
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    obstacles.clear();
    CHECK_TRUE(obstacles.add(ntoa::Obstacle<double>::point(rng.uniform_matrix<3, 1>() * 0.6)));
    const ntoa::Vector<double, Joints> q = rng.joints_within(model);
    ntoa::CriticalPointSet<double, 1, 1> cps;
    ntoa::ChainPose<double, Joints> pose;
    const double d = distance(q, cps, pose);
    const ntoa::Vector3<double> n_away = (cps.points[0].on_link_m - cps.points[0].on_obstacle_m) / d;
    const ntoa::Vector<double, Joints> gradient =
        ntoa::critical_point_jacobian_transpose_times(model, pose, cps.points[0], n_away);
    for (int c = 0; c < Joints; ++c) {
      const double h = 1e-6;
      ntoa::Vector<double, Joints> qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      ntoa::CriticalPointSet<double, 1, 1> scratch;
      ntoa::ChainPose<double, Joints> scratch_pose;
      const double fd = (distance(qp, scratch, scratch_pose) - distance(qm, scratch, scratch_pose)) / (2 * h);
      worst = ntoa::test::worse(worst, std::abs(gradient(c) - fd));
    }
  }
  return worst;
}

}  // namespace

TEST(RobotModels, TwoBodyLinkDistanceGradientMatchesCentralDifferences) {
  // No single body holds these capsules: UR5e base origin to wrist-1 origin (standard DH), and the Panda's
  // from the flange back to its shoulder (modified DH, ends given in reverse order).
  const ntoa::RobotSpec<6, 1> ur5e{ntoa::kUr5eSpec.convention, ntoa::kUr5eSpec.joints, {}, {{ntoa::frame_link(0, 4)}}};
  const ntoa::RobotSpec<7, 1> panda{
      ntoa::kPandaSpec.convention, ntoa::kPandaSpec.joints, ntoa::kPandaSpec.tool, {{ntoa::frame_link(8, 2)}}};
  const double standard = worst_two_body_gradient_error(ur5e, 93);
  const double modified = worst_two_body_gradient_error(panda, 94);
  std::printf(
      "\n  two-body links: distance gradient vs central differences over 200 configurations: UR5e %.1e, Panda %.1e",
      standard, modified);
  CHECK(standard < 1e-7);
  CHECK(modified < 1e-7);
}

TEST(RobotModels, ModelsRefuseWhatTheyCannotRepresent) {
  const ntoa::RobotModel<double, ntoa::kPandaJoints, ntoa::kPandaLinks> good = ntoa::panda_model<double>();
  CHECK_TRUE(good.is_valid());
  auto m = good;
  m.joint_min_rad(3) = m.joint_max_rad(3);
  CHECK_FALSE(m.is_valid());
  m = good;
  m.joint_acceleration_max_radps2(5) = 0;
  CHECK_FALSE(m.is_valid());
  m = good;
  m.tool.rotation(0, 1) = 0.01;  // not orthonormal
  CHECK_FALSE(m.is_valid());
  m = good;
  m.tool.rotation = -ntoa::Matrix3<double>::Identity();  // a reflection
  CHECK_FALSE(m.is_valid());
  m = good;
  m.base.rotation(2, 2) = 1.1;
  CHECK_FALSE(m.is_valid());
  m = good;
  m.links[2].to_body = ntoa::PandaModel<double>::kToolBody + 1;
  CHECK_FALSE(m.is_valid());
  m = good;
  m.links[2].body = -1;
  CHECK_FALSE(m.is_valid());

  // The built-in type holds only what the Panda uses: the modified convention, links in one body.
  auto narrow = ntoa::panda_model<double>();
  CHECK_TRUE(narrow.is_valid());
  narrow.convention = ntoa::DhConvention::standard;
  CHECK_FALSE(narrow.is_valid());
  narrow = ntoa::panda_model<double>();
  narrow.links[2].to_body = narrow.links[2].body + 2;
  CHECK_FALSE(narrow.is_valid());
}

TEST(RobotModels, BuiltInTypesCarryOnlyTheFeaturesTheirSpecsUse) {
  using namespace ntoa::robot_feature;
  CHECK_EQUAL(kStandardDh, ntoa::Pa10Model<double>::kFeatures);
  CHECK_EQUAL(kStandardDh, ntoa::Iiwa14Model<double>::kFeatures);
  CHECK_EQUAL(kModifiedDh, ntoa::PandaModel<double>::kFeatures);
  CHECK_EQUAL(kStandardDh, ntoa::Ur5eModel<double>::kFeatures);
  ntoa::RobotSpec<6, 2> spec{};
  spec.links = {{ntoa::frame_link(0, 1), ntoa::frame_link(2, 3)}};
  CHECK_EQUAL(kStandardDh, ntoa::features_of(spec));  // consecutive frame origins: one body each
  spec.links[1] = ntoa::frame_link(2, 4);
  CHECK_EQUAL(kStandardDh | kTwoBodyLinks, ntoa::features_of(spec));
  spec.base.position_m[2] = 0.5;
  spec.tool.rotation[0][0] = -1;
  spec.tool.rotation[1][1] = -1;
  spec.convention = ntoa::DhConvention::modified;
  CHECK_EQUAL(kModifiedDh | kTwoBodyLinks | kBaseTransform | kToolRotation, ntoa::features_of(spec));
}

namespace {

// An 8-joint arm (a 7-joint arm on a turntable offset from the base): standard DH with offsets.
constexpr ntoa::RobotSpec<8, 5> kEightJointSpec{
    ntoa::DhConvention::standard,
    {{{0.3, 0, 0.2, 0, -3, 3, 1, 5},
      {0, -M_PI / 2, 0.35, 0.1, -2.9, 2.9, 1.5, 5},
      {0, M_PI / 2, 0, 0, -2, 2, 1.5, 5},
      {0.05, -M_PI / 2, 0.4, 0, -2.9, 2.9, 1.5, 5},
      {-0.05, M_PI / 2, 0, 0, -2.5, 0.2, 1.5, 5},
      {0, -M_PI / 2, 0.38, 0, -2.9, 2.9, 2, 5},
      {0, M_PI / 2, 0, 0, -2, 2, 2, 5},
      {0, 0, 0.1, 0, -2.9, 2.9, 2, 5}}},
    {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0.05}},
    {{ntoa::frame_link(0, 1), ntoa::frame_link(1, 2), ntoa::frame_link(3, 4), ntoa::frame_link(5, 6),
      ntoa::frame_link(8, 9)}}};

// Position task with kP only from a start 5 cm off the desired point: the error must decay as (1 - h kP)^N,
// which needs the right Jacobian (a wrong axis or convention diverges or stalls).
template <typename Scalar, typename Model>
double decay_ratio(const Model& model_double, const ntoa::Vector<double, Model::kJoints>& q0) {
  using Controller = ntoa::NtoaController<ntoa::RobotModel<Scalar, Model::kJoints, Model::kLinks, Model::kFeatures>, 1>;
  Controller c;
  const auto model = model_double.template cast<Scalar>();
  ntoa::SchemeParams<Scalar> params{};
  params.kp = ntoa::lit<Scalar>(10);
  CHECK_EQUAL(static_cast<int>(ntoa::ConfigStatus::ok), static_cast<int>(c.configure(model, params, {})));
  ntoa::ChainPose<double, Model::kJoints> pose;
  ntoa::forward_kinematics(model_double, q0, pose);
  const ntoa::Vector3<double> target = pose.end_effector_m() + ntoa::Vector3<double>(0.03, -0.03, 0.03);
  typename Controller::Input in{ntoa::scalar_cast<Scalar>(q0), ntoa::scalar_cast<Scalar>(target),
                                ntoa::Vector3<Scalar>::Zero()};
  const Scalar dt = ntoa::lit<Scalar>(0.001);
  double first = 0, last = 0;
  for (int k = 0; k < 300; ++k) {
    const auto r = c.step(in, dt);
    CHECK_TRUE(r.status == ntoa::StepStatus::ok);
    const double e = ntoa::scalar_cast<double>(r.error_m).norm();
    if (k == 0) first = e;
    last = e;
    in.theta_rad += dt * r.qd_radps;
  }
  return last / (first * std::pow(1 - 0.001 * 10, 299));
}

template <typename Model>
void check_decay(const char* name, const Model& model, const ntoa::Vector<double, Model::kJoints>& q0) {
  const double d = decay_ratio<double>(model, q0), f = decay_ratio<float>(model, q0),
               x = decay_ratio<ntoa::Q32>(model, q0);
  std::printf("\n  %s (%d joints): error after 0.3 s / (1 - h kP)^N: double %.4f, float %.4f, Q31.32 %.4f", name,
              Model::kJoints, d, f, x);
  for (double ratio : {d, f, x}) CHECK(ratio > 0.9 && ratio < 1.1);
}

}  // namespace

TEST(RobotModels, TheControllerTracksOn6And7And8JointArmsInEveryScalar) {
  check_decay("UR5e", ntoa::ur5e_model<double>(),
              (ntoa::Vector<double, 6>() << 0, -1.2, 1.5, -1.9, -1.57, 0).finished());
  check_decay("Panda", ntoa::panda_model<double>(),
              (ntoa::Vector<double, 7>() << 0, -0.3, 0, -2.2, 0, 2.0, 0.8).finished());
  const auto eight = ntoa::model_from_spec<double>(kEightJointSpec);
  CHECK_TRUE(eight.is_valid());
  check_decay("8-joint arm", eight, (ntoa::Vector<double, 8>() << 0.2, 0.3, 0.5, 0.4, -1.2, 0.3, 0.9, 0).finished());
}
