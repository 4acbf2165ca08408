// The velocity damper (avoidance/velocity_damper.hpp) on the PA10 and the paper's point obstacle: each
// row's n^T J_C qd is the rate of its critical point's distance (against central differences of the
// distance itself), the tracking QP changes nothing where no constraint binds (its optimum is J^+ v_task),
// and where the task drives a link at the obstacle the QP's command keeps the damper's rate and d >= d_s
// along the motion it makes.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <random>
#include <vector>

#include "ntoa/avoidance/velocity_damper.hpp"
#include "ntoa/kinematics/pa10.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"
#include "ntoa/task/paper_scenes.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using Model = ntoa::Pa10Model<double>;
using Joints = ntoa::Vector<double, 7>;
constexpr int kRows = 32;
using Points = ntoa::CriticalPointSet<double, Model::kLinks, 1>;

struct Scene {
  Model model = ntoa::pa10_model<double>();
  ntoa::ObstacleSet<double, 1> obstacles;
  Scene() { obstacles.add(ntoa::paper_point_obstacle()); }

  Points points(const Joints& theta) const {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, theta, pose);
    Points p;
    ntoa::find_critical_points(model, pose, obstacles, p);
    return p;
  }
  double distance(const Joints& theta, int k) const { return points(theta).points[static_cast<std::size_t>(k)].distance_m; }
};

struct Damper {
  ntoa::Matrix<double, kRows, 7> c = ntoa::Matrix<double, kRows, 7>::Zero();
  ntoa::Vector<double, kRows> b = ntoa::Vector<double, kRows>::Zero();
  int rows = 0;
};

Damper damper_rows(const Scene& s, const Joints& theta, const ntoa::DamperParams<double>& p) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  Points points;
  ntoa::find_critical_points(s.model, pose, s.obstacles, points);
  Damper d;
  d.rows = ntoa::add_damper_rows(s.model, pose, points, p, d.c, d.b, 0);
  d.rows = ntoa::add_velocity_bound_rows(s.model.joint_velocity_max_radps, d.c, d.b, d.rows);
  return d;
}

// The damper-mode command for a desired tool velocity v at theta.
Joints damper_command(const Scene& s, const Joints& theta, const ntoa::Vector3<double>& v, const ntoa::DamperParams<double>& p,
                      ntoa::DenseQp<double, 7, kRows>& qp, ntoa::QpStatus& status) {
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  const ntoa::Matrix<double, 3, 7> jac = ntoa::end_effector_jacobian(pose);
  ntoa::JacobiSvd<double, 3, 7> svd;
  svd.compute(jac);
  const Joints tracking = ntoa::apply_pseudoinverse(svd, v, 0.0);
  ntoa::Matrix<double, 7, 7> h;
  Joints g;
  ntoa::tracking_objective(jac, v, tracking, 1e-3, h, g);
  const Damper d = damper_rows(s, theta, p);
  Joints qd;
  status = qp.solve(h, g, d.c, d.b, d.rows, qd);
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
    LONGS_EQUAL(points.count + 14, d.rows);  // one row per link (one obstacle), then the bounds
    for (int row = 0; row < points.count; ++row) {
      int k = 0;  // the row's point: rows come nearest first, each with b = damper_bound(its distance)
      while (k + 1 < points.count && std::fabs(ntoa::damper_bound(wide, points.points[static_cast<std::size_t>(k)].distance_m) - d.b(row)) > 0) ++k;
      const double eps = 1e-6;
      const double rate = (s.distance(theta + eps * qd, k) - s.distance(theta - eps * qd, k)) / (2 * eps);
      worst = std::max(worst, std::fabs(d.c.row(row).dot(qd) - rate));
      if (row > 0) CHECK(d.b(row) <= d.b(row - 1));  // nearer points first: the bound falls with the distance
      ++rows_checked;
    }
  }
  std::printf("\n  %d damper rows against central differences of the distance: max |n^T J_C qd - d'| = %.2e", rows_checked, worst);
  CHECK(worst < 1e-6);
}

TEST(VelocityDamper, WithNoConstraintBindingTheCommandIsTheTrackingCommand) {
  const Scene s;
  const ntoa::DamperParams<double> near{1.0, 0.02, 0.01};  // the obstacle is far beyond 2 cm at the paper's start
  const Joints theta = ntoa::paper_initial_joints();
  ntoa::DenseQp<double, 7, kRows> qp;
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
  ntoa::DenseQp<double, 7, kRows> qp;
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
  std::printf("\n  tool driven at the point obstacle for %.1f s: closest %.7f m with the damper (d_s %.2f m), %.5f m without; %d steps not optimal",
              steps * h, closest, p.safe_m, closest_free, infeasible);
  CHECK(closest_free < p.safe_m);  // the scene does threaten the clearance
  CHECK(closest >= p.safe_m - 1e-6);
  LONGS_EQUAL(0, infeasible);
}

// With fewer rows left than points inside the influence distance, the nearest points get them.
TEST(VelocityDamper, WhenRowsRunOutTheNearestPointsGetThem) {
  const Scene s;
  const ntoa::DamperParams<double> wide{1.0, 10.0, 0.05};
  const Joints theta = ntoa::paper_initial_joints();
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(s.model, theta, pose);
  const Points points = s.points(theta);
  ntoa::Matrix<double, 2, 7> c;
  ntoa::Vector<double, 2> b;
  LONGS_EQUAL(2, ntoa::add_damper_rows(s.model, pose, points, wide, c, b, 0));
  std::vector<double> distances;
  for (int k = 0; k < points.count; ++k) distances.push_back(points.points[static_cast<std::size_t>(k)].distance_m);
  std::sort(distances.begin(), distances.end());
  CHECK(points.count > 2);
  DOUBLES_EQUAL(ntoa::damper_bound(wide, distances[0]), b(0), 1e-15);
  DOUBLES_EQUAL(ntoa::damper_bound(wide, distances[1]), b(1), 1e-15);
}
