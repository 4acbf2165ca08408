// SPDX-License-Identifier: Apache-2.0
// The velocity damper (avoidance/velocity_damper.hpp) on the PA10 and the paper's point obstacle: each
// row's n^T J_C qd is the rate of its critical point's distance (against central differences of the
// distance itself), the tracking QP changes nothing where no constraint binds (its optimum is J^+ v_task),
// its H given as the factor H^-1/2 from the SVD is H (against Eigen's inverse),
// and where the task drives a link at the obstacle the QP's command keeps the damper's rate and d >= d_s
// along the motion it makes.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>
#include <vector>

#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/avoidance/velocity_damper.hpp"
#include "ntoa/robots/pa10.hpp"
#include "ntoa/linalg/dense_qp.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"
#include "ntoa/task/paper_scenes.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using Model = ntoa::Pa10Model<double>;
using Joints = ntoa::Vector<double, 7>;
constexpr int kRows = 18;  // the controller's: 32 constraints, 14 of them the velocity bounds (held as a box)
using Qp = ntoa::DenseQp<double, 7, kRows>;
using Points = ntoa::CriticalPointSet<double, Model::kLinks, 1>;

struct Scene {
  Model model = ntoa::pa10_model<double>();
  ntoa::ObstacleSet<double, 1> obstacles;
  explicit Scene(const ntoa::Obstacle<double>& o = ntoa::paper_point_obstacle()) { obstacles.add(o); }

  Points points(const Joints& theta) const {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, theta, pose);
    Points p;
    ntoa::find_critical_points(model, pose, obstacles, p);
    return p;
  }
  double distance(const Joints& theta, int k) const {
    return points(theta).points[static_cast<std::size_t>(k)].distance_m;
  }
};

// The point whose damper_bound(distance) is b (to rounding: a compiler may fuse the bound's product and
// difference in one place and not the other).
int point_of_bound(const Points& points, const ntoa::DamperParams<double>& p, double b) {
  const auto gap = [&](int i) {
    return std::fabs(ntoa::damper_bound(p, points.points[static_cast<std::size_t>(i)].distance_m) - b);
  };
  int k = 0;
  for (int m = 1; m < points.count; ++m) {
    if (gap(m) < gap(k)) k = m;
  }
  return k;
}

struct Damper {
  ntoa::Matrix<double, kRows, 7> c = ntoa::Matrix<double, kRows, 7>::Zero();
  ntoa::Vector<double, kRows> b = ntoa::Vector<double, kRows>::Zero();
  int rows = 0;
};

// A row per distance branch inside the influence distance, nearest first (on the point obstacle, a branch
// per link: its critical point).
Damper damper_rows(const Scene& s, const Joints& theta, const ntoa::DamperParams<double>& p) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  Points points;
  ntoa::find_critical_points(s.model, pose, s.obstacles, points);
  ntoa::DistanceBranches<double, kRows> branches;
  ntoa::collect_distance_branches(s.model, pose, s.obstacles, points, p.influence_m, branches);
  Damper d;
  for (int i = 0; i < branches.size(); ++i) {
    const ntoa::Vector3<double>* v = ntoa::velocity_if_moving(s.obstacles, branches[i].obstacle);
    ntoa::set_damper_row(s.model, pose, branches[i], ntoa::damper_law(p), v, d.c, d.b, d.rows++);
  }
  return d;
}

// The damper-mode command for a desired tool velocity v at theta.
Joints damper_command(const Scene& s, const Joints& theta, const ntoa::Vector3<double>& v,
                      const ntoa::DamperParams<double>& p, Qp& qp, ntoa::QpStatus& status) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  const ntoa::Matrix<double, 3, 7> jac = ntoa::end_effector_jacobian(pose);
  ntoa::JacobiSvd<double, 3, 7> svd;
  svd.compute(jac);
  const Joints tracking = ntoa::apply_pseudoinverse(svd, v, 0.0);
  ntoa::Matrix<double, 7, 7> factor;
  ntoa::tracking_factor(svd.row_basis(), svd.singular_values(), std::sqrt(1e-3), factor);
  const Damper d = damper_rows(s, theta, p);
  Joints qd;
  Qp::Box box;  // |qd_j| <= qd_max_j
  box.upper = s.model.joint_velocity_max_radps;
  box.lower = -box.upper;
  box.count = 7;
  status = qp.solve_factored(factor, tracking, box, d.c, d.b, d.rows, qd);
  return qd;
}

}  // namespace

TEST_GROUP(VelocityDamper){};

TEST(VelocityDamper, EachRowIsTheRateOfItsCriticalPointsDistance) {
  const Scene s;
  const ntoa::DamperParams<double> wide{1.0, 10.0, 0.05};  // every link inside the influence distance
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst = 0;
  int rows_checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Joints theta = ntoa::paper_initial_joints();
    for (int j = 0; j < 7; ++j) theta(j) += 0.3 * normal(rng);
    Joints qd;
    for (int j = 0; j < 7; ++j) qd(j) = normal(rng);
    const Damper d = damper_rows(s, theta, wide);
    const Points points = s.points(theta);
    LONGS_EQUAL(points.count, d.rows);  // one row per link (one obstacle)
    for (int row = 0; row < points.count; ++row) {
      const int k = point_of_bound(points, wide, d.b(row));
      const double eps = 1e-6;
      const double rate = (s.distance(theta + eps * qd, k) - s.distance(theta - eps * qd, k)) / (2 * eps);
      worst = std::max(worst, std::fabs(d.c.row(row).dot(qd) - rate));
      if (row > 0) CHECK(d.b(row) <= d.b(row - 1));  // nearer points first: the bound falls with the distance
      ++rows_checked;
    }
  }
  std::printf("\n  %d damper rows against central differences of the distance: max |n^T J_C qd - d'| = %.2e",
              rows_checked, worst);
  CHECK(worst < 1e-6);
}

// A moving obstacle's row asks for its approach rate on top of the damper's: b - damper_bound(d) is the rate
// at which the obstacle's own motion closes d (against central differences of d with the obstacle moved).
TEST(VelocityDamper, AMovingObstaclesRowAddsTheRateAtWhichItComesCloser) {
  const ntoa::DamperParams<double> wide{1.0, 10.0, 0.05};
  std::mt19937_64 rng(22);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst = 0, largest = 0;
  int rows_checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const ntoa::Vector3<double> v(normal(rng), normal(rng), normal(rng));
    const ntoa::Vector3<double> centre = ntoa::paper_point_obstacle().edges[0].a_m;
    const ntoa::Obstacle<double> still =
        trial % 2 == 0 ? ntoa::paper_point_obstacle() : ntoa::Obstacle<double>::sphere(centre, 0.05);
    const Scene s_still(still), s_moving(still.moving_at(v));
    Joints theta = ntoa::paper_initial_joints();
    for (int j = 0; j < 7; ++j) theta(j) += 0.3 * normal(rng);
    const Damper d_still = damper_rows(s_still, theta, wide), d_moving = damper_rows(s_moving, theta, wide);
    LONGS_EQUAL(d_still.rows, d_moving.rows);
    CHECK_TRUE(d_still.c == d_moving.c);  // the joints' part does not depend on the obstacle's motion
    const Points points = s_still.points(theta);
    for (int row = 0; row < d_still.rows; ++row) {
      const int k = point_of_bound(points, wide, d_still.b(row));
      const double eps = 1e-6;
      const Scene ahead(still.translated(eps * v)), behind(still.translated(-eps * v));
      const double closing = -(ahead.distance(theta, k) - behind.distance(theta, k)) / (2 * eps);
      worst = std::max(worst, std::fabs((d_moving.b(row) - d_still.b(row)) - closing));
      largest = std::max(largest, std::fabs(closing));
      ++rows_checked;
    }
  }
  std::printf(
      "\n  %d moving-obstacle rows against central differences: max |b - bound - closing rate| = %.2e (rates up to "
      "%.2f m/s)",
      rows_checked, worst, largest);
  CHECK(largest > 0.5);  // the obstacles did move the distances
  CHECK(worst < 1e-6);
}

TEST(VelocityDamper, WithNoConstraintBindingTheCommandIsTheTrackingCommand) {
  const Scene s;
  const ntoa::DamperParams<double> near{1.0, 0.02, 0.01};  // the obstacle is far beyond 2 cm at the paper's start
  const Joints theta = ntoa::paper_initial_joints();
  Qp qp;
  ntoa::QpStatus status{};
  const ntoa::Vector3<double> v(0.02, -0.01, 0.03);
  const Joints qd = damper_command(s, theta, v, near, qp, status);
  CHECK_TRUE(status == ntoa::QpStatus::optimal);
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  ntoa::JacobiSvd<double, 3, 7> svd;
  svd.compute(ntoa::end_effector_jacobian(pose));
  CHECK((qd - ntoa::apply_pseudoinverse(svd, v, 0.0)).cwiseAbs().maxCoeff() < 1e-12);
  LONGS_EQUAL(0, qp.active_count());
}

// The tool is driven straight at the obstacle, half as far again as it is: without the damper the nearest link
// passes it; with it d stays at d_s or above (integrated at 0.1 ms, so the discrete-time overshoot is
// far below the tolerance), while the task is tracked where the constraint allows.
TEST(VelocityDamper, DrivingTheToolAtTheObstacleKeepsTheSafeDistance) {
  const Scene s;
  const ntoa::DamperParams<double> p{2.0, 0.15, 0.05};
  Qp qp;
  Joints theta = ntoa::paper_initial_joints(), free_theta = theta;
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  const ntoa::Vector3<double> gap = ntoa::paper_point_obstacle().edges[0].a_m - pose.end_effector_m();
  const ntoa::Vector3<double> toward = gap.normalized();
  const double h = 1e-4;
  const int steps = static_cast<int>(1.5 * gap.norm() / 0.1 / h);  // at 0.1 m/s, half as far again as the obstacle
  double closest = 1e9, closest_free = 1e9;
  int infeasible = 0;
  for (int k = 0; k < steps; ++k) {
    const ntoa::Vector3<double> v = 0.1 * toward;
    ntoa::QpStatus status{};
    theta += h * damper_command(s, theta, v, p, qp, status);
    infeasible += status == ntoa::QpStatus::optimal ? 0 : 1;
    closest = std::min(closest, s.points(theta).min_distance_m());
    ntoa::forward_kinematics(s.model, free_theta, pose);
    ntoa::JacobiSvd<double, 3, 7> svd;
    svd.compute(ntoa::end_effector_jacobian(pose));
    free_theta += h * ntoa::apply_pseudoinverse(svd, v, 0.0);
    closest_free = std::min(closest_free, s.points(free_theta).min_distance_m());
  }
  std::printf(
      "\n  tool driven at the point obstacle for %.1f s: closest %.7f m with the damper (d_s %.2f m), %.5f m without; "
      "%d steps not optimal",
      steps * h, closest, p.safe_m, closest_free, infeasible);
  CHECK(closest_free < p.safe_m);  // the scene does threaten the clearance
  CHECK(closest >= p.safe_m - 1e-6);
  LONGS_EQUAL(0, infeasible);
}

// With fewer rows than branches inside the influence distance, the nearest get them.
TEST(VelocityDamper, WhenRowsRunOutTheNearestPointsGetThem) {
  const Scene s;
  const ntoa::DamperParams<double> wide{1.0, 10.0, 0.05};
  const Joints theta = ntoa::paper_initial_joints();
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  const Points points = s.points(theta);
  ntoa::DistanceBranches<double, 2> branches;
  ntoa::collect_distance_branches(s.model, pose, s.obstacles, points, wide.influence_m, branches);
  LONGS_EQUAL(2, branches.size());
  LONGS_EQUAL(points.count - 2, branches.dropped());
  std::vector<double> distances;
  for (int k = 0; k < points.count; ++k) distances.push_back(points.points[static_cast<std::size_t>(k)].distance_m);
  std::sort(distances.begin(), distances.end());
  CHECK(points.count > 2);
  DOUBLES_EQUAL(distances[0], branches[0].distance_m, 1e-15);
  DOUBLES_EQUAL(distances[1], branches[1].distance_m, 1e-15);
}

// The tracking QP's H = J^T J + mu I given as F = (H / mu)^-1/2 from the SVD of J (tracking_factor): F F^T
// against mu times Eigen's inverse of H, for random 3 x 7 Jacobians of full rank and of rank 2 (two parallel
// rows), and for 6 x 7 pose-task Jacobians; F symmetric, its entries within [-1, 1].
TEST(VelocityDamper, TheTrackingFactorIsTheInverseSquareRootOfTheRegularisedGram) {
  std::mt19937_64 rng(22);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double mu = 1e-2;
  double worst = 0, worst_pose = 0, largest = 0;
  const auto error = [mu](const ntoa::Matrix<double, 7, 7>& f, const auto& jac) {
    const ntoa::Matrix<double, 7, 7> reference =
        mu * (jac.transpose() * jac + mu * ntoa::Matrix<double, 7, 7>::Identity()).inverse();
    return (f * f.transpose() - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
  };
  for (int trial = 0; trial < 200; ++trial) {
    ntoa::Matrix<double, 3, 7> jac;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 7; ++k) jac(i, k) = normal(rng);
    if (trial % 2 == 1) jac.row(2) = 0.5 * jac.row(0);  // rank 2
    ntoa::JacobiSvd<double, 3, 7> svd;
    svd.compute(jac);
    ntoa::Matrix<double, 7, 7> f;
    ntoa::tracking_factor(svd.row_basis(), svd.singular_values(), std::sqrt(mu), f);
    worst = std::max(worst, error(f, jac));
    largest = std::max(largest, f.cwiseAbs().maxCoeff());
    CHECK((f - f.transpose()).cwiseAbs().maxCoeff() == 0.0);
    ntoa::Matrix<double, 6, 7> pose_jac;
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < 7; ++k) pose_jac(i, k) = normal(rng);
    ntoa::JacobiSvd<double, 6, 7> pose_svd;
    pose_svd.compute(pose_jac);
    ntoa::tracking_factor(pose_svd.row_basis(), pose_svd.singular_values(), std::sqrt(mu), f);
    worst_pose = std::max(worst_pose, error(f, pose_jac));
    largest = std::max(largest, f.cwiseAbs().maxCoeff());
  }
  std::printf(
      "\n  F F^T against mu (J^T J + mu I)^-1, relative: %.2e (3 x 7, full rank and rank 2), %.2e (6 x 7); max |F_ij| "
      "%.6f",
      worst, worst_pose, largest);
  CHECK(worst < 1e-10);
  CHECK(worst_pose < 1e-10);
  CHECK(largest <= 1.0 + 1e-12);
}
