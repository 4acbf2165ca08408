// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/velocity_damper.hpp - the clearance constraint beside the paper's escape
// velocity: for every critical point C_i (critical_points.hpp) whose distance d_i lies inside the influence
// distance d_i', the velocity damper of Faverjon & Tournassoud (1987)
//   n_i^T J_Ci(theta) qd - n_i^T v_obstacle >= -xi (d_i - d_s) / (d_i' - d_s),
// n_i the unit vector from the obstacle to C_i and v_obstacle the obstacle's velocity (Obstacle::velocity_mps),
// so n_i^T J_Ci qd - n_i^T v_obstacle is the rate of d_i; with the joint velocity bounds |qd_j| <= qd_max_j;
// and the QP that tracks NTOA's command as closely as these allow:
//   minimise 1/2 |J (qd - qd_t)|^2 + mu/2 |qd - qd_t|^2,   qd_t = J^+ v_task   (H = J^T J + mu I, positive definite)
// whose unconstrained minimum is qd_t itself, the paper's tracking command: where no constraint is active
// the mode changes nothing, and a constraint is met first through the null space (mu is small).
#pragma once

#include "ntoa/avoidance/critical_points.hpp"

namespace ntoa {

template <typename Scalar>
struct DamperParams {
  Scalar gain_xi;      // xi > 0, m/s: the approach speed the damper allows at the influence distance
  Scalar influence_m;  // d_i': no constraint beyond it
  Scalar safe_m;       // d_s: the distance the constraint keeps, 0 <= d_s < d_i'

  bool is_valid() const {
    return math::is_finite(gain_xi) && math::is_finite(influence_m) && math::is_finite(safe_m) && gain_xi > Scalar(0) &&
           safe_m >= Scalar(0) && influence_m > safe_m;
  }
};

// The damper's bound as its rows take it: the least rate of d_i it allows at distance d_i,
//   -xi (d_i - d_s) / (d_i' - d_s) = -k (d_i - d_s),   k = xi / (d_i' - d_s)   (1/s),
// k computed once (one quotient per step, not one per row).
template <typename Scalar>
struct DamperLaw {
  Scalar gain_per_s;
  Scalar safe_m;
  Scalar bound(Scalar distance_m) const { return -gain_per_s * (distance_m - safe_m); }
};
template <typename Scalar>
DamperLaw<Scalar> damper_law(const DamperParams<Scalar>& p) {
  return {p.gain_xi / (p.influence_m - p.safe_m), p.safe_m};
}
template <typename Scalar>
Scalar damper_bound(const DamperParams<Scalar>& p, Scalar distance_m) {
  return damper_law(p).bound(distance_m);
}

// h k, the share of the distance to d_s the damper lets one period of h close: at most 1 for the
// discrete-time margin (clearance_margin.hpp); beyond it the damper overshoots d_s.
template <typename Scalar>
Scalar damper_gain_per_period(const DamperParams<Scalar>& p, Scalar period_s) {
  return period_s * damper_law(p).gain_per_s;
}

// Row `row` for critical point cp (off the obstacle's centre line: axis_distance_m > 0) of an obstacle moving
// at *obstacle_velocity_mps (nullptr: a still one, no products): c = (J_Ci^T n)^T in the first Joints
// columns, b = law.bound(d) + n^T v_obstacle (an obstacle coming closer asks the point to move away at
// least as fast).
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures, int M, int Cols>
void set_damper_row(const RobotModel<Scalar, Joints, Links, Features>& model,
                    const ChainPose<Scalar, Joints, PoseFeatures>& pose, const CriticalPoint<Scalar>& cp,
                    const DamperLaw<Scalar>& law, const Vector3<Scalar>* obstacle_velocity_mps,
                    Matrix<Scalar, M, Cols>& c, Vector<Scalar, M>& b, int row) {
  static_assert(Cols >= Joints, "a column per joint");
  const Vector3<Scalar> n = (Scalar(1) / cp.axis_distance_m) * (cp.on_link_m - cp.on_obstacle_m);  // one quotient
  c.row(row).template head<Joints>() = critical_point_jacobian_transpose_times(model, pose, cp, n).transpose();
  b(row) = law.bound(cp.distance_m);
  if (obstacle_velocity_mps != nullptr) b(row) += n.dot(*obstacle_velocity_mps);
}

// The velocity set_damper_row takes for obstacle o of a set: nullptr for a still one.
template <typename Scalar, int Capacity>
const Vector3<Scalar>* velocity_if_moving(const ObstacleSet<Scalar, Capacity>& obstacles, int o) {
  return obstacles.is_moving(o) ? &obstacles[o].velocity_mps : nullptr;
}

// The tracking QP's objective 1/2 (qd - qd_t)^T H (qd - qd_t), H = J^T J + mu I, qd_t = J^+ v_task, in the
// form DenseQp::solve_factored takes, scaled by 1/mu (the same QP): with J = U S V_r^T (jacobi_svd.hpp; V_r's
// columns are zero beyond the rank),  H / mu = I + V_r (S^2 / mu) V_r^T,  so
//   F = (H / mu)^-1/2 = I - V_r diag(1 - r / sqrt(s_k^2 + mu)) V_r^T,   F F^T = mu H^-1,   r = sqrt(mu),
// from the SVD the step has already computed: no factorisation and no inverse. F's eigenvalues lie in
// (0, 1], so its entries and those of every J the solver derives from it lie in [-1, 1] (in Q31.32 their
// products take the short form). `root_mu` is r; F fills the first Joints rows and columns of f (a
// solver's own variables, beyond them, are left as they are).
template <typename Scalar, int Joints, int TaskDim, int V>
void tracking_factor(const Matrix<Scalar, Joints, TaskDim>& row_basis, const Vector<Scalar, TaskDim>& singular_values,
                     Scalar root_mu, Matrix<Scalar, V, V>& f) {
  static_assert(V >= Joints, "a variable per joint");
  const Scalar mu = root_mu * root_mu;
  Matrix<Scalar, Joints, TaskDim> shrunk;  // V_r diag(1 - r / sqrt(s_k^2 + mu))
  for (int k = 0; k < TaskDim; ++k) {
    const Scalar s = singular_values(k);
    shrunk.col(k) = (Scalar(1) - root_mu / math::sqrt(s * s + mu)) * row_basis.col(k);
  }
  for (int i = 0; i < Joints; ++i) {
    for (int j = 0; j <= i; ++j) {
      f(i, j) = -shrunk.row(i).dot(row_basis.row(j));
      f(j, i) = f(i, j);
    }
    f(i, i) += Scalar(1);
  }
}

}  // namespace ntoa
