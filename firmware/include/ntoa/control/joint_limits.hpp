// SPDX-License-Identifier: Apache-2.0
// ntoa/control/joint_limits.hpp - the joint-limit term (not in the paper, off in its
// experiments). Velocity bounds that let each joint come to rest at its position limit within its
// acceleration limit a_i, from the distance d to that limit: the largest speed from which braking at a_i in
// steps of period h stops within d (zero at or beyond the limit; sqrt(2 a d) when h = 0), d measured to a
// guard 1e-5 rad inside the limit (an integrator's or a drive's rounding then stays inside it), and the
// command kept within them by saturation in the null space (in the manner of Flacco, De Luca & Khatib
// 2012): the joint furthest beyond its bound is fixed at it and the task velocity is re-solved with the
// other joints, qd = qd_N + (J W)^+ (v_task - J qd_N) + P_W W qd_esc, until every joint is within its
// bounds. When the remaining joints cannot carry the task (rank(J W) < m), the task velocity is not kept
// and the result says so. At most `Joints` re-solutions, each one SVD; held joints sit exactly at their
// bounds (their columns of J W are zero, and so are their rows of every right singular vector).
#pragma once

#include <cstdint>

#include "ntoa/kinematics/robot_model.hpp"
#include "ntoa/linalg/pseudoinverse.hpp"

namespace ntoa {

template <typename Scalar, int Joints>
struct JointVelocityBounds {
  Vector<Scalar, Joints> lower_radps;  // <= 0
  Vector<Scalar, Joints> upper_radps;  // >= 0
};

namespace detail {
// Braking from v at a in steps of h (v, v - a h, ..., down to the last non-negative one) covers
// h ((m + 1) v - a h m (m + 1) / 2) with m = floor(v / (a h)); the largest v that covers at most d is
// d / ((m + 1) h) + a h m / 2 with m = floor(sqrt((a h / 2)^2 + 2 a d) / (a h) - 1/2) (no quotient by
// h^2: no overflow in fixed point). 0 for d <= 0.
template <typename Scalar>
Scalar stopping_speed(Scalar distance_rad, Scalar acceleration_radps2, Scalar period_s) {
  if (!(distance_rad > Scalar(0))) return Scalar(0);
  const Scalar two_a_d = Scalar(2) * acceleration_radps2 * distance_rad;
  if (!(period_s > Scalar(0))) return math::sqrt(two_a_d);
  const Scalar a_h = acceleration_radps2 * period_s, half = lit<Scalar>(0.5);
  Scalar steps = math::floor(math::sqrt(half * a_h * (half * a_h) + two_a_d) / a_h - half);  // m
  if (steps < Scalar(0)) steps = Scalar(0);  // rounding just below a step boundary
  return distance_rad / ((steps + Scalar(1)) * period_s) + half * a_h * steps;
}
}  // namespace detail

inline constexpr double kJointLimitGuard_rad = 1e-5;

template <typename Model>
JointVelocityBounds<typename Model::scalar_type, Model::kJoints> joint_velocity_bounds(
    const Model& model, const Vector<typename Model::scalar_type, Model::kJoints>& theta_rad,
    typename Model::scalar_type period_s) {
  using Scalar = typename Model::scalar_type;
  JointVelocityBounds<Scalar, Model::kJoints> b;
  const Scalar guard = lit<Scalar>(kJointLimitGuard_rad);
  for (int i = 0; i < Model::kJoints; ++i) {
    const Scalar a = model.joint_acceleration_max_radps2(i);
    b.upper_radps(i) = detail::stopping_speed(model.joint_max_rad(i) - guard - theta_rad(i), a, period_s);
    b.lower_radps(i) = -detail::stopping_speed(theta_rad(i) - (model.joint_min_rad(i) + guard), a, period_s);
  }
  return b;
}

// The joint furthest beyond its bounds among those not in `fixed` (bit i: joint i), -1 when all are within.
template <typename Scalar, int Joints>
int furthest_beyond(const Vector<Scalar, Joints>& qd, const JointVelocityBounds<Scalar, Joints>& b,
                    std::uint32_t fixed = 0) {
  static_assert(Joints <= 32, "one bit per joint");
  int worst = -1;
  Scalar worst_excess(0);
  for (int i = 0; i < Joints; ++i) {
    if ((fixed >> i) & 1u) continue;
    const Scalar above = qd(i) - b.upper_radps(i), below = b.lower_radps(i) - qd(i);
    const Scalar excess = above > below ? above : below;
    if (excess > worst_excess) {
      worst_excess = excess;
      worst = i;
    }
  }
  return worst;
}

struct JointLimitOutcome {
  bool active = false;         // a joint was held at a bound
  bool task_violated = false;  // the bounds could not be met with the task velocity kept
};

// Keeps qd (the scheme's command, J^+ v_task + P qd_esc) within b, as in the header. `escape_radps` is the
// escape command before its null-space projection (kappa qd_C; zero without escape). Works in place: the
// columns of `jacobian` and the entries of `escape_radps` of the held joints are zeroed (J W, W qd_esc), and
// `svd` ends with the factor of J W.
template <typename Scalar, int M, int N, int S>
JointLimitOutcome keep_within_bounds(Matrix<Scalar, M, N>& jacobian, Vector<Scalar, M> v_task,
                                     Vector<Scalar, N>& escape_radps, const JointVelocityBounds<Scalar, N>& b,
                                     Scalar damping, JacobiSvd<Scalar, M, N, S>& svd, Vector<Scalar, N>& qd) {
  JointLimitOutcome out;
  std::uint32_t fixed = 0;
  Vector<Scalar, N> held = Vector<Scalar, N>::Zero();  // qd_N: the fixed joints' velocities
  for (int round = 0; round < N; ++round) {
    const int j = furthest_beyond(qd, b, fixed);
    if (j < 0) return out;
    out.active = true;
    fixed |= 1u << j;
    held(j) = qd(j) > b.upper_radps(j) ? b.upper_radps(j) : b.lower_radps(j);
    v_task -= held(j) * jacobian.col(j);  // v_task - J qd_N, one held joint at a time
    jacobian.col(j).setZero();
    escape_radps(j) = Scalar(0);
    svd.compute(jacobian);
    if (svd.rank() < M) out.task_violated = true;
    qd = held + apply_pseudoinverse(svd, v_task, damping) + project_onto_null_space(svd, escape_radps);
  }
  return out;  // every joint held (J W = 0: rank 0, task_violated): qd = qd_N, on the bounds
}

}  // namespace ntoa
