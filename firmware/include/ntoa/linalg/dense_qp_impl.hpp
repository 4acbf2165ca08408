// SPDX-License-Identifier: Apache-2.0
// ntoa/linalg/dense_qp_impl.hpp - the steps of DenseQp's dual active-set method (dense_qp.hpp, which includes
// this file at its end; not to be included alone): H's factorisation, the choice of the violated constraint,
// Goldfarb-Idnani's partial and full steps, the Householder reflection that adds a constraint and the Givens
// rotations that drop one. Defined `inline`, as they were inside the class.
#pragma once

#include "ntoa/linalg/dense_qp.hpp"

namespace ntoa {

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::factorize(const MatrixN& h) -> bool {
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

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::most_violated(const Box& box, int bounds, const Constraints& c,
                                                                const Bounds& b, const VectorN& x, Scalar& slack) const
    -> int {
  Candidate any, warm;
  for (int i = 0; i < rows_; ++i) consider(i, row_dot(c, i, x) - b(i), any, warm);
  for (int j = 0; j < bounds; ++j) {
    consider(upper_bound(j), box.upper(j) - x(j), any, warm);
    consider(lower_bound(j), x(j) - box.lower(j), any, warm);
  }
  const Candidate& pick = warm.index >= 0 ? warm : any;
  slack = pick.slack;
  return pick.index;
}

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::satisfy(const Constraints& c, int p, Scalar slack, VectorN& x)
    -> QpStatus {
  Scalar u_p{};  // p's multiplier as it grows
  for (;;) {
    if (++iterations_ > MaxIterations) return QpStatus::iteration_cap;  // each pass adds or drops one
    const VectorN d = j_transpose_normal(c, p);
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
    // zn = |d_2|^2 (z = J_2 d_2): n_p's part outside the active normals' span, in H^-1's metric, tested
    // against an absolute threshold: H's scale matters (a caller who scales H by 1/mu makes an
    // independent normal look dependent 1/mu times sooner).
    const Scalar zn = normal_dot(c, p, z);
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

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::reflect_tail(const VectorN& d) ->
    typename DenseQp<Scalar, N, M, MaxIterations>::VectorN {
  Scalar scale(0);
  for (int k = q_; k < N; ++k) scale = math::abs(d(k)) > scale ? math::abs(d(k)) : scale;
  if (!(scale > Scalar(0))) return d;  // nothing to reflect
  const bool tiny = scale < smallest_reciprocal();
  const Scalar inverse_scale = tiny ? Scalar(0) : Scalar(1) / scale;
  VectorN v = VectorN::Zero();
  Scalar norm_sq(0);
  for (int k = q_; k < N; ++k) {
    v(k) = tiny ? d(k) / scale : d(k) * inverse_scale;
    norm_sq += v(k) * v(k);
  }
  const Scalar norm = math::sqrt(norm_sq);                // in [1, sqrt N]
  const Scalar alpha = v(q_) > Scalar(0) ? -norm : norm;  // the sign that adds to v_q, not cancels it
  const Scalar half_vv = norm_sq - alpha * v(q_);         // v^T v / 2 once v_q -= alpha: in [1, 2N]
  v(q_) -= alpha;
  const Scalar beta = Scalar(1) / half_vv;
  for (int i = 0; i < N; ++i) {
    Scalar w(0);
    for (int k = q_; k < N; ++k) w += j_(i, k) * v(k);
    w *= beta;
    for (int k = q_; k < N; ++k) j_(i, k) -= w * v(k);
  }
  VectorN reflected = d;
  reflected(q_) = alpha * scale;
  for (int k = q_ + 1; k < N; ++k) reflected(k) = Scalar(0);
  return reflected;
}

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::drop(int k) -> void {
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

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::givens(Scalar& a, Scalar& b, Scalar& cs, Scalar& sn) -> bool {
  if (a == Scalar(0) && b == Scalar(0)) return false;
  const Scalar scale = math::abs(a) > math::abs(b) ? math::abs(a) : math::abs(b);
  const bool tiny = scale < smallest_reciprocal();
  const Scalar inverse_scale = tiny ? Scalar(0) : Scalar(1) / scale;
  const Scalar as = tiny ? a / scale : a * inverse_scale, bs = tiny ? b / scale : b * inverse_scale;
  const Scalar unit = math::sqrt(as * as + bs * bs);  // in [1, sqrt 2]
  const Scalar inverse_unit = Scalar(1) / unit;
  cs = as * inverse_unit;
  sn = bs * inverse_unit;
  a = scale * unit;
  b = Scalar(0);
  return true;
}

template <typename Scalar, int N, int M, int MaxIterations>
inline auto DenseQp<Scalar, N, M, MaxIterations>::rotate_j(int col, Scalar cs, Scalar sn) -> void {
  for (int i = 0; i < N; ++i) {
    const Scalar x = j_(i, col), y = j_(i, col + 1);
    j_(i, col) = cs * x + sn * y;
    j_(i, col + 1) = cs * y - sn * x;
  }
}

}  // namespace ntoa
