// SPDX-License-Identifier: Apache-2.0
// ntoa/linalg/dense_qp.hpp - the small dense strictly convex QP of the clearance constraint (the
// velocity-damper inequalities, the joint velocity and joint-limit bounds, the task tracked as closely as
// they allow):
//   minimise 1/2 x^T H x + g^T x   subject to   c_i^T x >= b_i (i < rows),  lower_j <= x_j <= upper_j (j < count)
// (H symmetric positive definite) by the dual active-set method of Goldfarb & Idnani (1983, Math.
// Programming 27:1-33). It starts at the unconstrained minimum -H^-1 g and adds the most violated
// constraint, dropping those whose multiplier would turn negative; it keeps J = F Q (F F^T = H^-1: L^-T for
// H = L L^T, or any factor the caller gives; Q orthogonal) and the triangular R with J's first q columns'
// transposes times the active normals = [R; 0], so an iteration costs O(n^2 + rows n) and nothing is
// refactorised. A constraint joins by one Householder reflection of J's last n - q columns, leaves by Givens
// rotations of R's rows. Every iterate is dual feasible, so the first primal feasible one is the optimum; a
// violated constraint that no step can satisfy proves the constraints infeasible. The simple bounds need no
// rows: testing one is a subtraction, and its J^T n a row of J.
// Fixed sizes (N variables, at most M rows), no allocation, at most MaxIterations additions and drops per
// solve (then iteration_cap, with the last iterate). Warm start: among the violated constraints, those
// active at the end of the previous solve are added first (a control loop's active set changes little
// between steps).
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa {

enum class QpStatus : std::uint8_t {
  optimal,                // every constraint holds (to the tolerance) and every multiplier is >= 0
  infeasible,             // a violated constraint cannot be satisfied with the active ones held
  iteration_cap,          // MaxIterations additions and drops: x is the last, dual feasible iterate
  not_positive_definite,  // H's Cholesky factorisation met a pivot <= 0 (or a non-finite value); from
                          // solve_factored: a non-finite factor or minimum
  count
};

inline constexpr EnumNames<QpStatus> kQpStatusNames{
    {"optimal", "infeasible", "iteration_cap", "not_positive_definite"}};
static_assert(names_complete(kQpStatusNames), "every QpStatus has a name");
constexpr const char* to_string(QpStatus s) { return enum_name(s, kQpStatusNames); }

template <typename Scalar, int N, int M, int MaxIterations = 3 * (3 * N + M)>
class DenseQp {
  static_assert(N >= 1 && M >= 1, "a QP of at least one variable and one constraint");

 public:
  using VectorN = Vector<Scalar, N>;
  using MatrixN = Matrix<Scalar, N, N>;
  using Constraints = Matrix<Scalar, M, N>;  // row i: c_i^T
  using Bounds = Vector<Scalar, M>;
  static constexpr int kMaxIterations = MaxIterations;
  // Constraint indices: the rows 0 .. M - 1, then x_j's upper bound at upper_bound(j) and its lower bound
  // at lower_bound(j) (multiplier() and active() use them).
  static constexpr int kConstraints = M + 2 * N;
  static constexpr int upper_bound(int j) { return M + 2 * j; }
  static constexpr int lower_bound(int j) { return M + 2 * j + 1; }

  // Simple bounds lower_j <= x_j <= upper_j of the first `count` variables (the others are free). The
  // solver holds them without rows: testing one, or adding it, takes no product.
  struct Box {
    VectorN lower = VectorN::Zero();
    VectorN upper = VectorN::Zero();
    int count = 0;
  };

  // Solves with the first `rows` (0 .. M) constraints; x is the solution (or the last iterate).
  QpStatus solve(const MatrixN& h, const VectorN& g, const Constraints& c, const Bounds& b, int rows, VectorN& x) {
    begin(rows);
    if (!factorize(h)) return finish(QpStatus::not_positive_definite);
    unconstrained_minimum(g, x);
    return iterate(Box{}, c, b, x);
  }

  // The same QP given by a factor of H instead of H and g: `factor` F with F F^T = H^-1 (F^T H F = I; any
  // such F, triangular or not, starts the method as L^-T does) and `minimum` = -H^-1 g, the unconstrained
  // minimum. A caller who knows both in closed form skips the Cholesky factorisation and its inverse. A
  // non-finite F or minimum is refused as an unusable H (not_positive_definite). With `box`, the simple bounds
  // hold beside the rows.
  QpStatus solve_factored(const MatrixN& factor, const VectorN& minimum, const Box& box, const Constraints& c,
                          const Bounds& b, int rows, VectorN& x) {
    begin(rows);
    if (!all_finite(factor) || !all_finite(minimum)) return finish(QpStatus::not_positive_definite);
    j_ = factor;
    x = minimum;
    return iterate(box, c, b, x);
  }
  QpStatus solve_factored(const MatrixN& factor, const VectorN& minimum, const Constraints& c, const Bounds& b,
                          int rows, VectorN& x) {
    return solve_factored(factor, minimum, Box{}, c, b, rows, x);
  }

  // Forgets the warm start: the next solve adds the most violated constraints first, whatever was active.
  void forget_warm_start() { was_active_.fill(false); }

  int iterations() const { return iterations_; }  // additions and drops of the last solve
  int active_count() const { return q_; }
  int active(int k) const { return active_[static_cast<std::size_t>(k)]; }  // the k-th active constraint's index
  Scalar multiplier(int i) const { return multipliers_(i); }  // constraint i's Lagrange multiplier (0 inactive)

 private:
  static constexpr std::size_t at(int i) { return static_cast<std::size_t>(i); }
  // Violation and degeneracy threshold: 1024 units in the last place at 1 (2.3e-13 in double, 1.2e-4 in
  // float, 2.4e-7 in Q31.32), the scale of the constraints' rounding.
  static Scalar tolerance() { return math::epsilon<Scalar>() * lit<Scalar>(1024.0); }
  // Below it a reciprocal 1 / s is not taken (the quotients are): in Q31.32 it would pass 2^20 and lose
  // its range (and saturate below 2^-31); in float it could overflow for denormals.
  static Scalar smallest_reciprocal() { return lit<Scalar>(1.0 / 1048576.0); }

  void begin(int rows) {
    rows_ = rows < 0 ? 0 : (rows > M ? M : rows);
    iterations_ = 0;
    multipliers_.setZero();
    q_ = 0;
  }

  // From x, the unconstrained minimum, with J = j_: adds violated constraints until none is left.
  QpStatus iterate(const Box& box, const Constraints& c, const Bounds& b, VectorN& x) {
    const int bounds = box.count < 0 ? 0 : (box.count > N ? N : box.count);
    for (;;) {
      Scalar slack{};
      const int p = most_violated(box, bounds, c, b, x, slack);
      if (p < 0) return finish(QpStatus::optimal);
      const QpStatus s = satisfy(c, p, slack, x);
      if (s != QpStatus::optimal) return finish(s);
    }
  }

  // Records the active set (the next solve's warm start) and the multipliers.
  QpStatus finish(QpStatus s) {
    for (int i = 0; i < kConstraints; ++i) was_active_[at(i)] = false;
    for (int k = 0; k < q_; ++k) {
      was_active_[at(active_[at(k)])] = true;
      multipliers_(active_[at(k)]) = u_(k);
    }
    return s;
  }

  // H = L L^T, then J = L^-T (upper triangular): the columns of J span the space the active normals do not.
  bool factorize(const MatrixN& h);

  // x = -H^-1 g = -J J^T g.
  void unconstrained_minimum(const VectorN& g, VectorN& x) const {
    const VectorN jt_g = j_.transpose() * g;
    x = -(j_ * jt_g);
  }

  // The constraint to add next: the most violated among last solve's active ones, else among all (the first
  // `rows_` rows and the bounds of the first `bounds` variables); -1 when none is violated by more than the
  // tolerance. `slack` gets its c_p^T x - b_p (< 0).
  int most_violated(const Box& box, int bounds, const Constraints& c, const Bounds& b, const VectorN& x,
                    Scalar& slack) const;

  struct Candidate {
    int index = -1;
    Scalar slack = -tolerance();
  };
  void consider(int i, Scalar s, Candidate& any, Candidate& warm) const {
    if (!(s < any.slack || (was_active_[at(i)] && s < warm.slack)) || is_active(i)) return;
    if (s < any.slack) any = {i, s};
    if (was_active_[at(i)] && s < warm.slack) warm = {i, s};
  }

  // c_i^T x for row i. In fixed point, where a product is a call sequence on a core without a 64-bit
  // multiply, the exact zeros of c_i are skipped (a damper row has none beyond its link's joints); the sum is
  // the same, as fixed-point sums are exact.
  static Scalar row_dot(const Constraints& c, int i, const VectorN& x) {
    if constexpr (ScalarTraits<Scalar>::kHasExponent) {
      return c.row(i).dot(x);
    } else {
      Scalar s(0);
      for (int k = 0; k < N; ++k) {
        if (c(i, k) != Scalar(0)) s += c(i, k) * x(k);
      }
      return s;
    }
  }
  // n_i^T z for constraint i (a bound's normal is -e_j or e_j).
  static Scalar normal_dot(const Constraints& c, int i, const VectorN& z) {
    if (i < M) return row_dot(c, i, z);
    const int j = (i - M) / 2;
    return i == upper_bound(j) ? -z(j) : z(j);
  }
  // J^T n_i: a bound's is a row of J, a row's the sum over its non-zeros.
  VectorN j_transpose_normal(const Constraints& c, int i) const {
    if (i >= M) {
      const int j = (i - M) / 2;
      return i == upper_bound(j) ? VectorN(-j_.row(j).transpose()) : VectorN(j_.row(j).transpose());
    }
    VectorN d = VectorN::Zero();
    for (int k = 0; k < N; ++k) {
      if (c(i, k) != Scalar(0)) d += c(i, k) * j_.row(k).transpose();
    }
    return d;
  }

  bool is_active(int row) const {
    for (int k = 0; k < q_; ++k) {
      if (active_[at(k)] == row) return true;
    }
    return false;
  }

  // Steps 2-3 of Goldfarb-Idnani for the violated row p: partial (dual) steps that drop blocking active
  // constraints, until a full step makes p active; infeasible when neither step exists.
  QpStatus satisfy(const Constraints& c, int p, Scalar slack, VectorN& x);

  // Reflects d (= J^T n_p) so that only its first q + 1 entries are non-zero, the same on J's columns, and
  // appends d's head as R's new column.
  void add(int p, const VectorN& normal, Scalar u_p) {
    const VectorN d = reflect_tail(normal);
    for (int k = 0; k <= q_; ++k) r_(k, q_) = d(k);
    active_[at(q_)] = p;
    u_(q_) = u_p;
    ++q_;
  }

  // One Householder reflection P = I - beta v v^T of entries q.. (P a = alpha e_q for a, d's tail), applied to
  // J's columns q.. (J <- J P): one square root and two quotients, where a rotation per entry took a root
  // and four quotients each. Computed on a / max|a_k| (entries in [-1, 1], beta in [1/16, 1] for N <= 8):
  // in Q31.32 the squares of small entries would otherwise vanish, and beta lose its digits.
  // Returns d reflected: its head, alpha |a| at q, zeros after.
  VectorN reflect_tail(const VectorN& d);

  // Removes the k-th active constraint: R's column k goes, and Givens rotations of R's rows (and J's
  // columns) make the Hessenberg remainder triangular again.
  void drop(int k);

  // A rotation taking (a, b) to (h, 0), h = |(a, b)|; false when both are zero (nothing to rotate). Scaled
  // by max(|a|, |b|) first: in Q31.32, a^2 + b^2 is 0 below 1.5e-5 and the rotation would divide by it.
  static bool givens(Scalar& a, Scalar& b, Scalar& cs, Scalar& sn);

  // J's columns col and col + 1 by the rotation that acts on (d_col, d_col+1): J <- J G^T.
  void rotate_j(int col, Scalar cs, Scalar sn);

  MatrixN j_ = MatrixN::Zero();  // L^-T Q
  MatrixN r_ = MatrixN::Zero();  // upper triangular, q_ x q_ in use
  VectorN u_ = VectorN::Zero();  // the active constraints' multipliers
  std::array<int, N> active_{};  // their rows
  Vector<Scalar, kConstraints> multipliers_ = Vector<Scalar, kConstraints>::Zero();
  std::array<bool, kConstraints> was_active_{};
  int q_ = 0, rows_ = 0, iterations_ = 0;
};

}  // namespace ntoa

#include "ntoa/linalg/dense_qp_impl.hpp"  // IWYU pragma: export
