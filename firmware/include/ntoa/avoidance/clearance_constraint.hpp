// ntoa/avoidance/clearance_constraint.hpp - the damper mode's command (issue 19, beside the paper's escape
// velocity of eq. 6): the joint velocity closest to NTOA's tracking command J^+ v_task (the objective of
// velocity_damper.hpp) that keeps every velocity-damper row and the joint velocity bounds,
//   minimise 1/2 |J qd - v_task|^2 + mu/2 |qd - J^+ v_task|^2
//   subject to  n_i^T J_Ci qd >= -xi (d_i - d_s) / (d_i' - d_s),   lower_j <= qd_j <= upper_j,
// solved by DenseQp. When no command meets them all (the arm cannot move away fast enough within its
// bounds), the least-violating one: the damper rows relaxed by one common slack t >= 0 (a rate, m/s),
//   minimise the same + rho t + 1/2 t^2   subject to   n_i^T J_Ci qd + t >= b_i,  the bounds held exactly,
// whose rho (1000) is far above the objective's slope over the bounded velocities, so t is the least
// common violation the bounds allow. The slack is a variable of the one solver in both phases: in the
// first it touches no row and its optimum is 0, so the first phase is the constrained QP itself.
// The damper rows are those of the distance branches (distance_branches.hpp): a row per branch, nearest first.
// Fixed sizes, no allocation: Rows rows in all (2 per joint for the bounds, the damper rows, one for t >= 0).
// When a phase ends at the solver's iteration cap (or H is not positive definite), the command is not
// verified: the outcome says `unsolved` and the command is the last iterate within the bounds (or the stop).
#pragma once

#include "ntoa/avoidance/distance_branches.hpp"
#include "ntoa/avoidance/velocity_damper.hpp"
#include "ntoa/linalg/dense_qp.hpp"

namespace ntoa {

struct ClearanceOutcome {
  int damper_rows = 0;         // distance branches inside the influence distance that got a row
  int dropped_damper_rows = 0;  // branches inside it beyond the rows there are (the farthest ones)
  int active_damper_rows = 0;   // of the rows, those the command holds with equality (the damper acts)
  bool infeasible = false;      // no command keeps every row: the least-violating one was commanded
  bool unsolved = false;        // a phase reached the iteration cap (or H was not positive definite)
  int iterations = 0;           // the solver's additions and drops, both phases
};

// The regularisation mu of the tracking objective: small beside J^T J's non-zero eigenvalues (sigma^2 of
// an arm's Jacobian, 0.01 to 4 m^2), so the null space is used first, large enough for Q31.32's rounding
// (cond(H) <= 400).
template <typename Scalar>
Scalar clearance_tracking_regularisation() {
  return lit<Scalar>(0.01);
}

template <typename Scalar, int Joints, int Rows = 32>
class ClearanceSolver {
 public:
  static constexpr int kVariables = Joints + 1;  // qd and the slack t
  static constexpr int kRows = Rows;
  static constexpr int kMaxDamperRows = Rows - 2 * Joints - 1;
  static_assert(kMaxDamperRows >= 1, "room for the bounds, one damper row and the slack's row");
  using Qp = DenseQp<Scalar, kVariables, Rows>;

  // The command into qd. `tracking_radps` is J^+ v_task; `lower`/`upper` the joint velocity bounds (the
  // limits, or the joint-limit term's braking bounds), which must contain 0.
  template <typename Model, unsigned PoseFeatures, int MaxObstacles, int TaskDim>
  ClearanceOutcome solve(const Model& model, const ChainPose<Scalar, Joints, PoseFeatures>& pose,
                         const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                         const CriticalPointSet<Scalar, Model::kLinks, MaxObstacles>& critical, const DamperParams<Scalar>& params,
                         const Matrix<Scalar, TaskDim, Joints>& jacobian, const Vector<Scalar, TaskDim>& v_task,
                         const Vector<Scalar, Joints>& tracking_radps, const Vector<Scalar, Joints>& lower_radps,
                         const Vector<Scalar, Joints>& upper_radps, Vector<Scalar, Joints>& qd) {
    ClearanceOutcome out;
    violation_ = Scalar(0);
    tracking_objective(jacobian, v_task, tracking_radps, clearance_tracking_regularisation<Scalar>(), h_, g_);
    h_.row(Joints).setZero();
    h_.col(Joints).setZero();
    h_(Joints, Joints) = Scalar(1);
    g_(Joints) = Scalar(0);
    c_.setZero();
    int rows = add_velocity_bound_rows(lower_radps, upper_radps, c_, b_, 0);
    const int first_damper = rows;
    collect_distance_branches(model, pose, obstacles, critical, params.influence_m, branches_);
    for (int i = 0; i < branches_.size(); ++i) set_damper_row(model, pose, branches_[i], params, c_, b_, rows++);
    out.damper_rows = branches_.size();
    out.dropped_damper_rows = branches_.dropped();
    const QpStatus first = qp_.solve(h_, g_, c_, b_, rows, x_);
    out.iterations = qp_.iterations();
    if (first == QpStatus::infeasible) {
      out.infeasible = true;
      out.unsolved = least_violating(first_damper, rows) != QpStatus::optimal;
      out.iterations += qp_.iterations();
    } else if (first != QpStatus::optimal) {
      out.unsolved = true;
      if (first == QpStatus::not_positive_definite) x_.setZero();  // the stop
    }
    qd = x_.template head<Joints>();
    clamp(lower_radps, upper_radps, qd);  // never beyond a bound (the solver meets them to its tolerance)
    for (int i = first_damper; i < first_damper + out.damper_rows; ++i) {
      if (qp_.multiplier(i) > Scalar(0)) ++out.active_damper_rows;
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

  QpStatus least_violating(int first_damper, int rows) {
    for (int i = first_damper; i < rows; ++i) c_(i, Joints) = Scalar(1);
    c_.row(rows).setZero();
    c_(rows, Joints) = Scalar(1);  // t >= 0
    b_(rows) = Scalar(0);
    g_(Joints) = slack_weight();
    const QpStatus status = qp_.solve(h_, g_, c_, b_, rows + 1, x_);
    if (status == QpStatus::not_positive_definite) x_.setZero();  // the stop
    violation_ = x_(Joints) > Scalar(0) ? x_(Joints) : Scalar(0);
    return status;
  }

  // Within [lower, upper] (which contain 0: a non-finite result becomes the stop).
  static void clamp(const Vector<Scalar, Joints>& lower, const Vector<Scalar, Joints>& upper, Vector<Scalar, Joints>& qd) {
    if (!all_finite(qd)) qd.setZero();
    qd = qd.cwiseMax(lower).cwiseMin(upper);
  }

  Qp qp_{};
  DistanceBranches<Scalar, kMaxDamperRows> branches_{};
  Matrix<Scalar, kVariables, kVariables> h_ = Matrix<Scalar, kVariables, kVariables>::Zero();
  Vector<Scalar, kVariables> g_ = Vector<Scalar, kVariables>::Zero();
  Matrix<Scalar, Rows, kVariables> c_ = Matrix<Scalar, Rows, kVariables>::Zero();
  Vector<Scalar, Rows> b_ = Vector<Scalar, Rows>::Zero();
  Vector<Scalar, kVariables> x_ = Vector<Scalar, kVariables>::Zero();
  Scalar violation_{};
};

}  // namespace ntoa
