// ntoa/avoidance/velocity_damper.hpp - the clearance constraint of issue 19 beside the paper's escape
// velocity: for every critical point C_i (critical_points.hpp) whose distance d_i lies inside the influence
// distance d_i', the velocity damper of Faverjon & Tournassoud (1987)
//   n_i^T J_Ci(theta) qd - n_i^T v_obstacle >= -xi (d_i - d_s) / (d_i' - d_s),
// n_i the unit vector from the obstacle to C_i (so n_i^T J_Ci qd is the rate of d_i), with the joint
// velocity bounds |qd_j| <= qd_max_j; and the QP that tracks NTOA's command as closely as these allow:
//   minimise 1/2 |J qd - v_task|^2 + mu/2 |qd - J^+ v_task|^2    (H = J^T J + mu I, positive definite)
// whose unconstrained minimum is J^+ v_task itself, the paper's tracking command: where no constraint is
// active the mode changes nothing, and a constraint is met first through the null space (mu is small).
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/avoidance/critical_points.hpp"
#include "ntoa/linalg/dense_qp.hpp"

namespace ntoa {

template <typename Scalar>
struct DamperParams {
  Scalar gain_xi;       // xi > 0, m/s: the approach speed the damper allows at the influence distance
  Scalar influence_m;   // d_i': no constraint beyond it
  Scalar safe_m;        // d_s: the distance the constraint keeps, 0 <= d_s < d_i'

  bool is_valid() const {
    return math::is_finite(gain_xi) && math::is_finite(influence_m) && math::is_finite(safe_m) && gain_xi > Scalar(0) &&
           safe_m >= Scalar(0) && influence_m > safe_m;
  }
};

// h k = h xi / (d_i' - d_s), the share of the distance to d_s the damper lets one period of h close: at most
// 1 for the discrete-time margin (clearance_margin.hpp); beyond it the damper overshoots d_s.
template <typename Scalar>
Scalar damper_gain_per_period(const DamperParams<Scalar>& p, Scalar period_s) {
  return period_s * p.gain_xi / (p.influence_m - p.safe_m);
}

// The least rate of d_i the damper allows at distance d_i: -xi (d_i - d_s) / (d_i' - d_s).
template <typename Scalar>
Scalar damper_bound(const DamperParams<Scalar>& p, Scalar distance_m) {
  return -p.gain_xi * (distance_m - p.safe_m) / (p.influence_m - p.safe_m);
}

// Row `row` for critical point cp (off the obstacle's centre line: axis_distance_m > 0): c = (J_Ci^T n)^T in
// the first Joints columns, b = damper_bound(d).
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int M, int Cols>
void set_damper_row(const RobotModel<Scalar, Joints, Links, Features>& model, const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                    const CriticalPoint<Scalar>& cp, const DamperParams<Scalar>& params, Matrix<Scalar, M, Cols>& c,
                    Vector<Scalar, M>& b, int row) {
  static_assert(Cols >= Joints, "a column per joint");
  const Vector3<Scalar> n = (cp.on_link_m - cp.on_obstacle_m) / cp.axis_distance_m;
  c.row(row).template head<Joints>() = critical_point_jacobian_transpose_times(model, pose, cp, n).transpose();
  b(row) = damper_bound(params, cp.distance_m);
}

// Appends one row per critical point inside the influence distance, c_i = (J_Ci^T n_i)^T and b_i =
// damper_bound(d_i) (a still obstacle), from row `rows`; returns the new row count. The rows' first Joints
// columns are written; further columns (a solver's own variables) are left as they are. When more points lie
// inside than the M - rows rows left, the nearest ones get rows (bounded: one pass over the points per row).
// A point on the obstacle's centre line has no direction and adds no row (contact is the controller's verdict).
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int MaxObstacles, int M, int Cols>
int add_damper_rows(const RobotModel<Scalar, Joints, Links, Features>& model, const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                    const CriticalPointSet<Scalar, Links, MaxObstacles>& critical, const DamperParams<Scalar>& params,
                    Matrix<Scalar, M, Cols>& c, Vector<Scalar, M>& b, int rows) {
  static_assert(Cols >= Joints, "a column per joint");
  std::array<bool, static_cast<std::size_t>(Links * MaxObstacles)> taken{};
  while (rows < M) {
    int next = -1;  // the nearest point inside the influence distance not yet taken
    for (int k = 0; k < critical.count; ++k) {
      const CriticalPoint<Scalar>& cp = critical.points[static_cast<std::size_t>(k)];
      if (taken[static_cast<std::size_t>(k)] || cp.distance_m >= params.influence_m || !(cp.axis_distance_m > Scalar(0))) continue;
      if (next < 0 || cp.distance_m < critical.points[static_cast<std::size_t>(next)].distance_m) next = k;
    }
    if (next < 0) break;
    taken[static_cast<std::size_t>(next)] = true;
    set_damper_row(model, pose, critical.points[static_cast<std::size_t>(next)], params, c, b, rows++);
  }
  return rows;
}

// Appends the joint velocity bounds lower_j <= qd_j <= upper_j (2 Joints rows: -qd_j >= -upper_j and
// qd_j >= lower_j) from row `rows`; the rows are zero beyond column j.
template <typename Scalar, int Joints, int M, int Cols>
int add_velocity_bound_rows(const Vector<Scalar, Joints>& lower_radps, const Vector<Scalar, Joints>& upper_radps,
                            Matrix<Scalar, M, Cols>& c, Vector<Scalar, M>& b, int rows) {
  static_assert(M >= 2 * Joints && Cols >= Joints, "room for both bounds of every joint");
  for (int j = 0; j < Joints && rows + 2 <= M; ++j) {
    c.row(rows).setZero();
    c(rows, j) = Scalar(-1);
    b(rows) = -upper_radps(j);
    c.row(rows + 1).setZero();
    c(rows + 1, j) = Scalar(1);
    b(rows + 1) = lower_radps(j);
    rows += 2;
  }
  return rows;
}
template <typename Scalar, int Joints, int M, int Cols>
int add_velocity_bound_rows(const Vector<Scalar, Joints>& max_radps, Matrix<Scalar, M, Cols>& c, Vector<Scalar, M>& b, int rows) {
  return add_velocity_bound_rows(Vector<Scalar, Joints>(-max_radps), max_radps, c, b, rows);
}

// The tracking QP's objective for the task Jacobian J (TaskDim x Joints), the task velocity v_task and the
// tracking command J^+ v_task: H = J^T J + mu I, g = -(J^T v_task + mu J^+ v_task), in the first Joints
// rows and columns of h and g (a solver's own variables, beyond them, are left as they are).
template <typename Scalar, int TaskDim, int Joints, int V>
void tracking_objective(const Matrix<Scalar, TaskDim, Joints>& jacobian, const Vector<Scalar, TaskDim>& v_task,
                        const Vector<Scalar, Joints>& tracking_radps, Scalar mu, Matrix<Scalar, V, V>& h, Vector<Scalar, V>& g) {
  static_assert(V >= Joints, "a variable per joint");
  h.template topLeftCorner<Joints, Joints>() = jacobian.transpose() * jacobian;
  for (int j = 0; j < Joints; ++j) h(j, j) += mu;
  g.template head<Joints>() = -(jacobian.transpose() * v_task + mu * tracking_radps);
}

}  // namespace ntoa
