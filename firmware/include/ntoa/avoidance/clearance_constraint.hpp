// SPDX-License-Identifier: Apache-2.0
// ntoa/avoidance/clearance_constraint.hpp - the damper mode's command (beside the paper's escape
// velocity of eq. 6): the joint velocity closest to NTOA's tracking command J^+ v_task (the objective of
// velocity_damper.hpp) that keeps every velocity-damper row and the joint velocity bounds,
//   minimise 1/2 |J (qd - qd_t)|^2 + mu/2 |qd - qd_t|^2,   qd_t = J^+ v_task
//   subject to  n_i^T J_Ci qd >= -xi (d_i - d_s) / (d_i' - d_s) + n_i^T v_obstacle,   lower_j <= qd_j <= upper_j,
// solved by DenseQp. When no command meets them all (the arm cannot move away fast enough within its
// bounds: from below d_s, or from an obstacle that comes closer faster than the arm can retreat), the
// least-violating one: the damper rows relaxed by one common slack t >= 0 (a rate, m/s),
//   minimise the same + rho t + 1/2 t^2   subject to   n_i^T J_Ci qd + t >= b_i,  the bounds held exactly,
// whose rho (1000) is far above the objective's slope over the bounded velocities, so t is the least
// common violation the bounds allow. The slack is a variable of the one solver in both phases: in the
// first it touches no row and its optimum is 0, so the first phase is the constrained QP itself.
// The damper rows are those of the distance branches (distance_branches.hpp): a row per branch, nearest first.
// H is given to the solver as a factor, from the SVD of J the step already has (tracking_factor): in
// fixed point that of H / mu (the objective scaled by 1/mu: the same solution; the factor's entries within
// [-1, 1], where Q31.32's products take the short form), in floating point that of H itself (float's
// threshold of 1024 ulp would call a short row in a stiff direction dependent at H / mu's scale). t's block
// of H is 1, so the factor is block diagonal.
// Fixed sizes, no allocation: Rows constraints in all: the joint velocity bounds (2 per joint, held by the
// solver as simple bounds, without rows), the damper rows and one row for t >= 0.
// When a phase ends at the solver's iteration cap (or its factor of H is not finite), the command is not
// verified: the outcome says `unsolved` and the command is the last iterate within the bounds (or the stop).
#pragma once

#include <cstdint>

#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/avoidance/velocity_damper.hpp"
#include "ntoa/linalg/dense_qp.hpp"
#include "ntoa/linalg/jacobi_svd.hpp"

namespace ntoa {

struct ClearanceOutcome {
  int damper_rows = 0;          // distance branches inside the influence distance that got a row
  int dropped_damper_rows = 0;  // branches inside it beyond the rows there are (the farthest ones)
  int active_damper_rows = 0;   // of the rows, those the command holds with equality (the damper acts)
  bool infeasible = false;      // no command keeps every row: the least-violating one was commanded
  bool unsolved = false;        // a phase reached the iteration cap (or the factor of H was not finite)
  int iterations = 0;           // the solver's additions and drops, both phases
  std::uint32_t held_at_upper = 0, held_at_lower = 0;  // bit j: joint j's upper / lower bound is active
};

// The regularisation mu of the tracking objective, given by its square root (tracking_factor's r): small
// beside J^T J's non-zero eigenvalues (sigma^2 of an arm's Jacobian, 0.01 to 4 m^2), so the null space is
// used first, large enough for Q31.32's rounding (cond(H) <= 400). mu = 0.01.
template <typename Scalar>
Scalar clearance_tracking_regularisation_root() {
  return lit<Scalar>(0.1);
}

template <typename Scalar, int Joints, int Rows = 32>
class ClearanceSolver {
 public:
  static constexpr int kVariables = Joints + 1;  // qd and the slack t
  static constexpr int kRows = Rows;
  static constexpr int kGeneralRows = Rows - 2 * Joints;  // the damper rows and t >= 0
  static constexpr int kMaxDamperRows = kGeneralRows - 1;
  static_assert(kMaxDamperRows >= 1, "room for the bounds, one damper row and the slack's row");
  static_assert(Joints <= 32, "a bit per joint in ClearanceOutcome");
  using Qp = DenseQp<Scalar, kVariables, kGeneralRows>;

  // The command into qd. `svd` is that of the task Jacobian J, `tracking_radps` NTOA's command J^+ v_task;
  // `lower`/`upper` the joint velocity bounds (the limits, or the joint-limit term's braking bounds), which
  // must contain 0.
  template <typename Model, unsigned PoseFeatures, int MaxObstacles, int TaskDim, int SvdSweeps>
  ClearanceOutcome solve(const Model& model, const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                         const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                         const CriticalPointSet<Scalar, Model::kLinks, MaxObstacles>& critical,
                         const DamperParams<Scalar>& params, const JacobiSvd<Scalar, TaskDim, Joints, SvdSweeps>& svd,
                         const Vector<Scalar, Joints>& tracking_radps, const Vector<Scalar, Joints>& lower_radps,
                         const Vector<Scalar, Joints>& upper_radps, Vector<Scalar, Joints>& qd) {
    ClearanceOutcome out;
    violation_ = Scalar(0);
    factor_.setZero();
    const Scalar root_mu = clearance_tracking_regularisation_root<Scalar>();
    tracking_factor(svd.row_basis(), svd.singular_values(), root_mu, factor_);  // (H / mu)^-1/2
    if constexpr (ScalarTraits<Scalar>::kHasExponent) {
      factor_ *= Scalar(1) / root_mu;  // H^-1/2: the scale DenseQp's absolute degeneracy threshold is set for
      factor_(Joints, Joints) = Scalar(1);
    } else {
      factor_(Joints, Joints) = root_mu;  // H / mu, its factor's entries within [-1, 1]: t's block is 1 / mu
    }
    minimum_.template head<Joints>() = tracking_radps;
    minimum_(Joints) = Scalar(0);
    box_.lower.template head<Joints>() = lower_radps;
    box_.upper.template head<Joints>() = upper_radps;
    box_.count = Joints;
    c_.setZero();
    int rows = 0;
    collect_distance_branches(model, pose, obstacles, critical, params.influence_m, branches_);
    const DamperLaw<Scalar> law = damper_law(params);
    for (int i = 0; i < branches_.size(); ++i) {
      const CriticalPoint<Scalar>& branch = branches_[i];
      set_damper_row(model, pose, branch, law, velocity_if_moving(obstacles, branch.obstacle), c_, b_, rows++);
    }
    out.damper_rows = branches_.size();
    out.dropped_damper_rows = branches_.dropped();
    const QpStatus first = qp_.solve_factored(factor_, minimum_, box_, c_, b_, rows, x_);
    out.iterations = qp_.iterations();
    if (first == QpStatus::infeasible) {
      out.infeasible = true;
      out.unsolved = least_violating(rows) != QpStatus::optimal;
      out.iterations += qp_.iterations();
    } else if (first != QpStatus::optimal) {
      out.unsolved = true;
      if (first == QpStatus::not_positive_definite) x_.setZero();  // the stop
    }
    qd = x_.template head<Joints>();
    clamp(lower_radps, upper_radps, qd);  // never beyond a bound (the solver meets them to its tolerance)
    for (int i = 0; i < out.damper_rows; ++i) {
      if (qp_.multiplier(i) > Scalar(0)) ++out.active_damper_rows;
    }
    for (int j = 0; j < Joints; ++j) {
      if (qp_.multiplier(Qp::upper_bound(j)) > Scalar(0)) out.held_at_upper |= std::uint32_t{1} << j;
      if (qp_.multiplier(Qp::lower_bound(j)) > Scalar(0)) out.held_at_lower |= std::uint32_t{1} << j;
    }
    return out;
  }

  // t of the last least-violating command (0 when the constraints held): how far below its damper bound
  // the worst row's rate is, m/s.
  Scalar violation_mps() const { return violation_; }
  const Qp& qp() const { return qp_; }
  // The next solve starts cold (the controller's reset: no copy of the solver's matrices in the step).
  void forget_warm_start() { qp_.forget_warm_start(); }

 private:
  static Scalar slack_weight() { return lit<Scalar>(1000.0); }

  QpStatus least_violating(int rows) {
    for (int i = 0; i < rows; ++i) c_(i, Joints) = Scalar(1);
    c_.row(rows).setZero();
    c_(rows, Joints) = Scalar(1);  // t >= 0
    b_(rows) = Scalar(0);
    minimum_(Joints) = -slack_weight();  // of rho t + 1/2 t^2
    const QpStatus status = qp_.solve_factored(factor_, minimum_, box_, c_, b_, rows + 1, x_);
    if (status == QpStatus::not_positive_definite) x_.setZero();  // the stop
    violation_ = x_(Joints) > Scalar(0) ? x_(Joints) : Scalar(0);
    return status;
  }

  // Within [lower, upper] (which contain 0: a non-finite result becomes the stop).
  static void clamp(const Vector<Scalar, Joints>& lower, const Vector<Scalar, Joints>& upper,
                    Vector<Scalar, Joints>& qd) {
    if (!all_finite(qd)) qd.setZero();
    qd = qd.cwiseMax(lower).cwiseMin(upper);
  }

  Qp qp_{};
  DistanceBranches<Scalar, kMaxDamperRows> branches_{};
  Matrix<Scalar, kVariables, kVariables> factor_ = Matrix<Scalar, kVariables, kVariables>::Zero();  // H^-1/2
  Vector<Scalar, kVariables> minimum_ = Vector<Scalar, kVariables>::Zero();                         // -H^-1 g
  typename Qp::Box box_{};  // the joint velocity bounds (t is free)
  Matrix<Scalar, kGeneralRows, kVariables> c_ = Matrix<Scalar, kGeneralRows, kVariables>::Zero();
  Vector<Scalar, kGeneralRows> b_ = Vector<Scalar, kGeneralRows>::Zero();
  Vector<Scalar, kVariables> x_ = Vector<Scalar, kVariables>::Zero();
  Scalar violation_{};
};

}  // namespace ntoa
