// SPDX-License-Identifier: Apache-2.0
// Forward kinematics and Jacobians of the PA10 and the iiwa 14 against Orocos KDL on random joint
// configurations, and point Jacobians of arbitrary link points against central finite differences.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "kdl_peer.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "ntoa/robots/iiwa14.hpp"
#include "ntoa/robots/pa10.hpp"
#include "random_matrices.hpp"

#include <CppUTest/TestHarness.h>

namespace {

constexpr int kConfigurations = 1000;

struct KdlComparison {
  double worst_position_m = 0;
  double worst_rotation = 0;
  double worst_jacobian = 0;
};

template <int Links, unsigned Features>
KdlComparison compare_with_kdl(const ntoa::RobotModel<double, 7, Links, Features>& model, std::uint64_t seed) {
  const KDL::Chain chain = ntoa::test::kdl_chain(model);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  ntoa::test::Random rng(seed);
  KdlComparison out;
  ntoa::ChainPose<double, 7> pose;
  for (int n = 0; n < kConfigurations; ++n) {
    const ntoa::Vector<double, 7> q = rng.joints_within(model);
    ntoa::forward_kinematics(model, q, pose);
    const KDL::JntArray kq = ntoa::test::to_kdl(q);
    for (int frame = 1; frame <= 7; ++frame) {
      KDL::Frame f;
      CHECK_EQUAL(0, fk.JntToCart(kq, f, frame));
      for (int r = 0; r < 3; ++r) {
        out.worst_position_m =
            std::max(out.worst_position_m, std::abs(pose.origin_m[static_cast<std::size_t>(frame)](r) - f.p(r)));
        for (int c = 0; c < 3; ++c) {
          out.worst_rotation =
              std::max(out.worst_rotation, std::abs(pose.rotation[static_cast<std::size_t>(frame)](r, c) - f.M(r, c)));
        }
      }
    }
    KDL::Jacobian kj(7);
    CHECK_EQUAL(0, jac_solver.JntToJac(kq, kj));
    const ntoa::Matrix<double, 3, 7> j = ntoa::end_effector_jacobian(pose);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 7; ++c)
        out.worst_jacobian =
            std::max(out.worst_jacobian, std::abs(j(r, c) - kj(static_cast<unsigned>(r), static_cast<unsigned>(c))));
  }
  return out;
}

// Central differences of the world position of a body-fixed point; returns the worst entry error.
template <int Links, unsigned Features>
double worst_finite_difference_error(const ntoa::RobotModel<double, 7, Links, Features>& model, std::uint64_t seed) {
  ntoa::test::Random rng(seed);
  ntoa::ChainPose<double, 7> pose, plus, minus;
  const double h = 1e-6;
  double worst = 0;
  for (int n = 0; n < kConfigurations; ++n) {
    const ntoa::Vector<double, 7> q = rng.joints_within(model);
    const int body = rng.integer(0, 7);
    const ntoa::Vector3<double> local(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.5));
    ntoa::forward_kinematics(model, q, pose);
    const ntoa::Vector3<double> p = pose.to_world(body, local);
    const ntoa::Matrix<double, 3, 7> j = ntoa::point_jacobian(pose, body, p);
    for (int c = 0; c < 7; ++c) {
      ntoa::Vector<double, 7> qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      ntoa::forward_kinematics(model, qp, plus);
      ntoa::forward_kinematics(model, qm, minus);
      const ntoa::Vector3<double> fd = (plus.to_world(body, local) - minus.to_world(body, local)) / (2 * h);
      worst = std::max(worst, (j.col(c) - fd).cwiseAbs().maxCoeff());
      if (c >= body) CHECK_TRUE(j.col(c).isZero(0.0));  // later joints do not move the point
    }
    // J^T v without forming J agrees with the matrix product.
    const ntoa::Vector3<double> v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    CHECK(((j.transpose() * v) - ntoa::point_jacobian_transpose_times(pose, body, p, v)).norm() < 1e-14);
  }
  return worst;
}

}  // namespace

TEST_GROUP(Kinematics){};

namespace {
template <int Links, unsigned Features>
void check_against_kdl(const char* name, const ntoa::RobotModel<double, 7, Links, Features>& model,
                       std::uint64_t seed) {
  const KdlComparison c = compare_with_kdl(model, seed);
  std::printf("\n  %s vs KDL over %d configurations: position %.2e m, rotation %.2e, Jacobian %.2e", name,
              kConfigurations, c.worst_position_m, c.worst_rotation, c.worst_jacobian);
  CHECK(c.worst_position_m <= 1e-12);
  CHECK(c.worst_rotation <= 1e-12);
  CHECK(c.worst_jacobian <= 1e-12);
}
}  // namespace

TEST(Kinematics, Pa10MatchesKdlWithin1e12) { check_against_kdl("PA10", ntoa::pa10_model<double>(), 21); }

TEST(Kinematics, Iiwa14MatchesKdlWithin1e12) { check_against_kdl("iiwa14", ntoa::iiwa14_model<double>(), 22); }

TEST(Kinematics, PointJacobiansMatchCentralDifferences) {
  const double pa10 = worst_finite_difference_error(ntoa::pa10_model<double>(), 23);
  const double iiwa = worst_finite_difference_error(ntoa::iiwa14_model<double>(), 24);
  std::printf("\n  point Jacobian vs central differences (h = 1e-6): PA10 %.2e, iiwa14 %.2e", pa10, iiwa);
  CHECK(pa10 < 1e-8);
  CHECK(iiwa < 1e-8);
}

TEST(Kinematics, Pa10GeometryMatchesTheDataSheet) {
  const auto model = ntoa::pa10_model<double>();
  CHECK_TRUE(model.is_valid());
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(model, ntoa::Vector<double, 7>(ntoa::Vector<double, 7>::Zero()), pose);
  // Stretched upright: the tool tip sits at 0.317 + 0.45 + 0.48 + 0.07 + 0.20 m above the base.
  CHECK_TRUE(pose.end_effector_m().isApprox(ntoa::Vector3<double>(0, 0, 1.517), 1e-15));
  DOUBLES_EQUAL(177.0 * M_PI / 180.0, model.joint_max_rad(0), 1e-15);
  DOUBLES_EQUAL(-94.0 * M_PI / 180.0, model.joint_min_rad(1), 1e-15);
  // The links are the segments base-shoulder-elbow-wrist-tip.
  const ntoa::Vector3<double> elbow = pose.to_world(model.links[1].body, model.links[1].to_local_m);
  CHECK_TRUE(elbow.isApprox(ntoa::Vector3<double>(0, 0, 0.767), 1e-15));
  CHECK_TRUE(pose.to_world(model.links[3].body, model.links[3].to_local_m).isApprox(pose.end_effector_m()));
}

TEST(Kinematics, FloatModelAgreesWithDouble) {
  const auto md = ntoa::pa10_model<double>();
  const auto mf = md.cast<float>();
  ntoa::test::Random rng(25);
  ntoa::ChainPose<double, 7> pd;
  ntoa::ChainPose<float, 7> pf;
  for (int n = 0; n < 100; ++n) {
    const ntoa::Vector<double, 7> q = rng.joints_within(md);
    ntoa::forward_kinematics(md, q, pd);
    ntoa::forward_kinematics(mf, ntoa::Vector<float, 7>(q.cast<float>()), pf);
    CHECK((pd.end_effector_m() - pf.end_effector_m().cast<double>()).norm() < 2e-6);
  }
}
