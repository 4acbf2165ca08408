// ntoa/linalg/dense_qp.hpp - the small dense strictly convex QP of the clearance constraint (issue 19: the
// velocity-damper inequalities, the joint velocity and joint-limit bounds, the task tracked as closely as
// they allow):
//   minimise 1/2 x^T H x + g^T x   subject to   c_i^T x >= b_i,  i < rows     (H symmetric positive definite)
// by the dual active-set method of Goldfarb & Idnani (1983, Math. Programming 27:1-33). It starts at the
// unconstrained minimum -H^-1 g and adds the most violated constraint, dropping those whose multiplier would
// turn negative; it keeps J = L^-T Q (H = L L^T, Q R the QR factorisation of L^-1 times the active normals)
// and the triangular R, so an iteration costs O(n^2 + rows n) and nothing is refactorised. Every iterate is
// dual feasible, so the first primal feasible one is the optimum; a violated constraint that no step can
// satisfy proves the constraints infeasible.
// Fixed sizes (N variables, at most M constraints), no allocation, at most MaxIterations additions and drops
// per solve (then iteration_cap, with the last iterate). Warm start: among the violated constraints, those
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
  not_positive_definite,  // H's Cholesky factorisation met a pivot <= 0 (or a non-finite value)
};

inline constexpr std::array<const char*, 4> kQpStatusNames{{"optimal", "infeasible", "iteration_cap", "not_positive_definite"}};
constexpr const char* to_string(QpStatus s) { return enum_name(s, kQpStatusNames); }

template <typename Scalar, int N, int M, int MaxIterations = 3 * (N + M)>
class DenseQp {
  static_assert(N >= 1 && M >= 1, "a QP of at least one variable and one constraint");

 public:
  using VectorN = Vector<Scalar, N>;
  using MatrixN = Matrix<Scalar, N, N>;
  using Constraints = Matrix<Scalar, M, N>;  // row i: c_i^T
  using Bounds = Vector<Scalar, M>;
  static constexpr int kMaxIterations = MaxIterations;

  // Solves with the first `rows` (0 .. M) constraints; x is the solution (or the last iterate).
  QpStatus solve(const MatrixN& h, const VectorN& g, const Constraints& c, const Bounds& b, int rows, VectorN& x) {
    rows_ = rows < 0 ? 0 : (rows > M ? M : rows);
    iterations_ = 0;
    multipliers_.setZero();
    if (!factorize(h)) return finish(QpStatus::not_positive_definite);
    unconstrained_minimum(g, x);
    q_ = 0;
    for (;;) {
      Scalar slack{};
      const int p = most_violated(c, b, x, slack);
      if (p < 0) return finish(QpStatus::optimal);
      const QpStatus s = satisfy(c, p, slack, x);
      if (s != QpStatus::optimal) return finish(s);
    }
  }

  // Forgets the warm start: the next solve adds the most violated constraints first, whatever was active.
  void forget_warm_start() { was_active_.fill(false); }

  int iterations() const { return iterations_; }           // additions and drops of the last solve
  int active_count() const { return q_; }
  int active(int k) const { return active_[static_cast<std::size_t>(k)]; }  // the k-th active constraint's row
  Scalar multiplier(int row) const { return multipliers_(row); }              // its Lagrange multiplier (0 inactive)

 private:
  static constexpr std::size_t at(int i) { return static_cast<std::size_t>(i); }
  // Violation and degeneracy threshold: 1024 units in the last place at 1 (2.3e-13 in double, 1.2e-4 in
  // float, 2.4e-7 in Q31.32), the scale of the constraints' rounding.
  static Scalar tolerance() { return math::epsilon<Scalar>() * lit<Scalar>(1024.0); }

  // Records the active set (the next solve's warm start) and the multipliers.
  QpStatus finish(QpStatus s) {
    for (int i = 0; i < M; ++i) was_active_[at(i)] = false;
    for (int k = 0; k < q_; ++k) {
      was_active_[at(active_[at(k)])] = true;
      multipliers_(active_[at(k)]) = u_(k);
    }
    return s;
  }

  // H = L L^T, then J = L^-T (upper triangular): the columns of J span the space the active normals do not.
  bool factorize(const MatrixN& h) {
    MatrixN l = MatrixN::Zero();
    for (int j = 0; j < N; ++j) {
      Scalar d = h(j, j);
      for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
      if (!(d > Scalar(0)) || !math::is_finite(d)) return false;
      l(j, j) = math::sqrt(d);
      for (int i = j + 1; i < N; ++i) {
        Scalar s = h(i, j);
        for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
        l(i, j) = s / l(j, j);
      }
    }
    // Column k of L^-1 by forward substitution; J = (L^-1)^T.
    j_.setZero();
    for (int k = 0; k < N; ++k) {
      for (int i = k; i < N; ++i) {
        Scalar s = i == k ? Scalar(1) : Scalar(0);
        for (int m = k; m < i; ++m) s -= l(i, m) * j_(k, m);
        j_(k, i) = s / l(i, i);
      }
    }
    return true;
  }

  // x = -H^-1 g = -J J^T g.
  void unconstrained_minimum(const VectorN& g, VectorN& x) const {
    const VectorN jt_g = j_.transpose() * g;
    x = -(j_ * jt_g);
  }

  // The row to add next: the most violated among last solve's active rows, else among all; -1 when none
  // is violated by more than the tolerance. `slack` gets c_p^T x - b_p (< 0).
  int most_violated(const Constraints& c, const Bounds& b, const VectorN& x, Scalar& slack) const {
    int best = -1, best_warm = -1;
    Scalar worst = -tolerance(), worst_warm = -tolerance();
    for (int i = 0; i < rows_; ++i) {
      if (is_active(i)) continue;
      const Scalar s = c.row(i).dot(x) - b(i);
      if (s < worst) {
        worst = s;
        best = i;
      }
      if (was_active_[at(i)] && s < worst_warm) {
        worst_warm = s;
        best_warm = i;
      }
    }
    const int p = best_warm >= 0 ? best_warm : best;
    if (p >= 0) slack = c.row(p).dot(x) - b(p);
    return p;
  }

  bool is_active(int row) const {
    for (int k = 0; k < q_; ++k) {
      if (active_[at(k)] == row) return true;
    }
    return false;
  }

  // Steps 2-3 of Goldfarb-Idnani for the violated row p: partial (dual) steps that drop blocking active
  // constraints, until a full step makes p active; infeasible when neither step exists.
  QpStatus satisfy(const Constraints& c, int p, Scalar slack, VectorN& x) {
    Scalar u_p{};  // p's multiplier as it grows
    for (;;) {
      if (++iterations_ > MaxIterations) return QpStatus::iteration_cap;  // each pass adds or drops one
      const VectorN n_p = c.row(p).transpose();
      const VectorN d = j_.transpose() * n_p;
      VectorN z = VectorN::Zero();  // primal direction: the part of H^-1 n_p the active normals leave
      for (int k = q_; k < N; ++k) z += d(k) * j_.col(k);
      VectorN r = VectorN::Zero();  // dual direction of the active multipliers: R^-1 d_1
      for (int k = q_ - 1; k >= 0; --k) {
        Scalar s = d(k);
        for (int m = k + 1; m < q_; ++m) s -= r_(k, m) * r(m);
        r(k) = s / r_(k, k);
      }
      int block = -1;  // the active constraint whose multiplier reaches 0 first
      Scalar t1{};
      for (int k = 0; k < q_; ++k) {
        if (r(k) > tolerance() && (block < 0 || u_(k) / r(k) < t1)) {
          t1 = u_(k) / r(k);
          block = k;
        }
      }
      const Scalar zn = z.dot(n_p);
      const bool full = zn > tolerance();
      if (!full && block < 0) return QpStatus::infeasible;
      const Scalar t2 = full ? -slack / zn : Scalar(0);
      const bool partial = block >= 0 && (!full || t1 < t2);
      const Scalar t = partial ? t1 : t2;
      for (int k = 0; k < q_; ++k) u_(k) -= t * r(k);
      u_p += t;
      if (full) {
        x += t * z;
        slack += t * zn;
      }
      if (partial) {
        drop(block);
        continue;
      }
      add(p, d, u_p);
      return QpStatus::optimal;  // this constraint is satisfied; the caller looks for the next
    }
  }

  // Rotates d (= J^T n_p) so that only its first q + 1 entries are non-zero, the same on J's columns, and
  // appends d's head as R's new column.
  void add(int p, VectorN d, Scalar u_p) {
    for (int k = N - 1; k > q_; --k) rotate_columns(d(k - 1), d(k), k - 1);
    for (int k = 0; k <= q_; ++k) r_(k, q_) = d(k);
    active_[at(q_)] = p;
    u_(q_) = u_p;
    ++q_;
  }

  // Removes the k-th active constraint: R's column k goes, and Givens rotations of R's rows (and J's
  // columns) make the Hessenberg remainder triangular again.
  void drop(int k) {
    for (int m = k; m + 1 < q_; ++m) {
      active_[at(m)] = active_[at(m + 1)];
      u_(m) = u_(m + 1);
      for (int i = 0; i <= m + 1; ++i) r_(i, m) = r_(i, m + 1);
    }
    --q_;
    for (int m = k; m < q_; ++m) {
      Scalar a = r_(m, m), b = r_(m + 1, m);
      Scalar cs{}, sn{};
      if (!givens(a, b, cs, sn)) continue;
      for (int col = m; col < q_; ++col) {
        const Scalar x = r_(m, col), y = r_(m + 1, col);
        r_(m, col) = cs * x + sn * y;
        r_(m + 1, col) = cs * y - sn * x;
      }
      rotate_j(m, cs, sn);
    }
    for (int i = 0; i < N; ++i) r_(i, q_) = Scalar(0);
  }

  // A rotation taking (a, b) to (h, 0), h = |(a, b)|; false when both are zero (nothing to rotate). Scaled
  // by max(|a|, |b|) first: in Q31.32, a^2 + b^2 is 0 below 1.5e-5 and the rotation would divide by it.
  static bool givens(Scalar& a, Scalar& b, Scalar& cs, Scalar& sn) {
    if (a == Scalar(0) && b == Scalar(0)) return false;
    const Scalar scale = math::abs(a) > math::abs(b) ? math::abs(a) : math::abs(b);
    const Scalar as = a / scale, bs = b / scale;
    const Scalar unit = math::sqrt(as * as + bs * bs);  // in [1, sqrt 2]
    cs = as / unit;
    sn = bs / unit;
    a = scale * unit;
    b = Scalar(0);
    return true;
  }

  void rotate_columns(Scalar& a, Scalar& b, int col) {
    Scalar cs{}, sn{};
    if (givens(a, b, cs, sn)) rotate_j(col, cs, sn);
  }

  // J's columns col and col + 1 by the rotation that acts on (d_col, d_col+1): J <- J G^T.
  void rotate_j(int col, Scalar cs, Scalar sn) {
    for (int i = 0; i < N; ++i) {
      const Scalar x = j_(i, col), y = j_(i, col + 1);
      j_(i, col) = cs * x + sn * y;
      j_(i, col + 1) = cs * y - sn * x;
    }
  }

  MatrixN j_ = MatrixN::Zero();  // L^-T Q
  MatrixN r_ = MatrixN::Zero();  // upper triangular, q_ x q_ in use
  VectorN u_ = VectorN::Zero();  // the active constraints' multipliers
  std::array<int, N> active_{};  // their rows
  Bounds multipliers_ = Bounds::Zero();
  std::array<bool, M> was_active_{};
  int q_ = 0, rows_ = 0, iterations_ = 0;
};

}  // namespace ntoa
