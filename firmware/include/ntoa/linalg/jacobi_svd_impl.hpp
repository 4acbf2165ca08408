// SPDX-License-Identifier: Apache-2.0
// ntoa/linalg/jacobi_svd_impl.hpp - the definitions of JacobiSvd (jacobi_svd.hpp, which includes this file at its
// end; not to be included alone): the bounded sweep loop, the scaled and warm starts, the column-pair rotation
// and its small-angle form, and the left vectors' re-orthonormalisation.
#pragma once

#include "ntoa/linalg/jacobi_svd.hpp"

namespace ntoa {

template <typename Scalar, int M, int N, int S>
void JacobiSvd<Scalar, M, N, S>::clear() {
  u_.setIdentity();
  basis().setZero();
  sigma_.setZero();
  rank_threshold_ = Scalar(0);
  rank_ = 0;
  sweeps_ = 0;
  has_factor_ = false;
}

template <typename Scalar, int M, int N, int S>
SvdStatus JacobiSvd<Scalar, M, N, S>::factorize(const Matrix<Scalar, M, N>& j, bool warm) {
  if (warm) reorthonormalize_left_vectors();
  const Matrix<Scalar, M, M> start = u_;
  clear();
  Scalar scale(0);
  if (!finite_max_abs(j, scale)) return status_ = SvdStatus::invalid_input;
  if (!(scale > Scalar(0))) return status_ = SvdStatus::converged;  // J = 0: rank 0
  if (warm) u_ = start;
  start_from(j, scale, warm);

  // Squared column norms are computed once and then updated by each rotation; a norm that the update
  // shrinks by more than half is recomputed from its column (the update would cancel, see below).
  Vector<Scalar, M> norm_sq;
  for (int c = 0; c < M; ++c) norm_sq(c) = b_.col(c).squaredNorm();
  // A column whose squared norm is below eps^2 * ||B||_F^2 is numerically zero and is not rotated
  // (exactly zero in fixed point, where eps^2 is below one ulp).
  Scalar negligible_sq(0);
  if constexpr (ScalarTraits<Scalar>::kHasExponent) {
    const Scalar eps = math::epsilon<Scalar>();
    negligible_sq = eps * eps * norm_sq.sum();
  }

  status_ = SvdStatus::sweep_cap_reached;
  for (int sweep = 0; sweep < S; ++sweep) {
    bool rotated = false;
    for (int i = 0; i < M - 1; ++i) {
      for (int k = i + 1; k < M; ++k) rotated = orthogonalize_pair(i, k, negligible_sq, norm_sq) || rotated;
    }
    sweeps_ = sweep + 1;
    if (!rotated) {
      status_ = SvdStatus::converged;
      break;
    }
  }
  sort_and_normalize(scale);
  has_factor_ = true;
  // Entries near the scalar's largest value can have singular values beyond it (found by the step
  // fuzzer: two entries of 1.47e308 give sigma = 2.08e308): reported as invalid input, not as Inf.
  if (!all_finite(sigma_)) {
    clear();
    return status_ = SvdStatus::invalid_input;
  }
  return status_;
}

// b_ = J^T U / scale: scaled so the largest entry of J is 1 (squared norms can then neither overflow nor
// underflow), U the identity from scratch or the carried left vectors.
template <typename Scalar, int M, int N, int S>
void JacobiSvd<Scalar, M, N, S>::start_from(const Matrix<Scalar, M, N>& j, Scalar scale, bool warm) {
  b_.template bottomRows<kPadded - N>().setZero();
  // 1 / scale overflows for a subnormal scale (found by the step fuzzer: J with one entry of 2.4e-319
  // gave Inf * 0 = NaN); then divide, which the common case avoids (one reciprocal, 21 multiplies).
  const Scalar inverse = Scalar(1) / scale;
  if (!math::is_finite(inverse)) {
    u_.setIdentity();
    b_.template topRows<N>() = j.transpose() / scale;
  } else if (warm) {
    b_.template topRows<N>() = j.transpose() * (u_ * inverse);
  } else {
    b_.template topRows<N>() = j.transpose() * inverse;
  }
}

// U <- U (3 I - U^T U) / 2: one Newton-Schulz step towards the nearest orthogonal matrix, which squares
// the orthogonality error of U (a few ulp after a factorisation) so that it stays at rounding level.
template <typename Scalar, int M, int N, int S>
void JacobiSvd<Scalar, M, N, S>::reorthonormalize_left_vectors() {
  const Matrix<Scalar, M, M> defect = Matrix<Scalar, M, M>::Identity() - u_.transpose() * u_;
  u_ += (u_ * defect) * lit<Scalar>(0.5);
}

// One pass over J: false at the first NaN or Inf; otherwise max_abs = max |J_ij|.
template <typename Scalar, int M, int N, int S>
bool JacobiSvd<Scalar, M, N, S>::finite_max_abs(const Matrix<Scalar, M, N>& j, Scalar& max_abs) {
  max_abs = Scalar(0);
  for (int c = 0; c < N; ++c) {
    for (int r = 0; r < M; ++r) {
      if (!math::is_finite(j(r, c))) return false;
      const Scalar a = math::abs(j(r, c));
      if (a > max_abs) max_abs = a;
    }
  }
  return true;
}

// One Jacobi rotation making columns i and k of b_ orthogonal (Rutishauser's stable form).
// Returns false when the pair is already orthogonal to tolerance or one column is negligible.
template <typename Scalar, int M, int N, int S>
// cppcheck-suppress constParameter ; norm_sq is written through Eigen's operator(), which cppcheck cannot see
bool JacobiSvd<Scalar, M, N, S>::orthogonalize_pair(int i, int k, Scalar negligible_sq, Vector<Scalar, M>& norm_sq) {
  const Scalar alpha = norm_sq(i);
  const Scalar beta = norm_sq(k);
  if (alpha <= negligible_sq || beta <= negligible_sq) return false;
  const Scalar gamma = b_.col(i).dot(b_.col(k));
  if (is_orthogonal(alpha, beta, gamma)) return false;

  const Rotation r = rotation_for(gamma, beta - alpha);
  if (r.unit_cosine) {
    rotate_columns_small_angle(b_, i, k, r.s);
    rotate_columns_small_angle(u_, i, k, r.s);
  } else {
    rotate_columns(b_, i, k, r.c, r.s);
    rotate_columns(u_, i, k, r.c, r.s);
  }
  // The rotation zeroes the pair's inner product; it moves t * gamma of squared norm from column i to k.
  norm_sq(i) = alpha - r.moved;
  norm_sq(k) = beta + r.moved;
  // alpha - t gamma loses relative accuracy when it cancels; a column that lost most of its norm is
  // exactly the small one whose direction matters, so its norm is taken from the column itself.
  if (norm_sq(i) < lit<Scalar>(0.5) * alpha) norm_sq(i) = b_.col(i).squaredNorm();
  if (norm_sq(k) < lit<Scalar>(0.5) * beta) norm_sq(k) = b_.col(k).squaredNorm();
  return true;
}

// The rotation (c, s = c t) that makes a pair with inner product gamma and d = beta - alpha orthogonal:
// t = tan(theta) with tan(2 theta) = 2 gamma / d, the smaller root, t = 2 x / (1 + sqrt(1 + 4 x^2)) for
// x = gamma / d. Three regimes, each exact to rounding:
// - small, |x| <= 2^-k with 2^-2k <= eps / 16: t = x and c = 1 (one division);
// - moderate, |x| <= 2^-m with 5 2^-7m <= eps / 16: the series t = x - x^3 + 2 x^5 (next term -5 x^7) and
//   c = 1 / sqrt(1 + t^2) = 1 - t^2 / 2 + 3 t^4 / 8 (next term -5 t^6 / 16): one division, no root;
// - otherwise t = 2 gamma / q with q = d + sign(d) sqrt(d^2 + 4 gamma^2). Then c = |q| / w and
//   s = 2 gamma sign(q) / w with w^2 = q^2 + 4 gamma^2 = 2 |q| root: two square roots and two divisions,
//   and zeta^2 = (d / 2 gamma)^2 (which could overflow) never formed.
// A warm-started factorisation (update()) rotates almost only in the first two regimes.
template <typename Scalar, int M, int N, int S>
typename JacobiSvd<Scalar, M, N, S>::Rotation JacobiSvd<Scalar, M, N, S>::rotation_for(Scalar gamma, Scalar d) {
  const Scalar abs_gamma = math::abs(gamma), abs_d = math::abs(d);
  if (abs_gamma <= angle_ratio<kSmallAngle>() * abs_d) {
    const Scalar t = gamma / d;
    return {Scalar(1), t, t * gamma, true};
  }
  if (abs_gamma <= angle_ratio<kModerateAngle>() * abs_d) {
    const Scalar x = gamma / d;
    const Scalar x2 = x * x;
    const Scalar t = x * (Scalar(1) - x2 + lit<Scalar>(2.0) * (x2 * x2));
    const Scalar t2 = t * t;
    const Scalar c = Scalar(1) - lit<Scalar>(0.5) * t2 + lit<Scalar>(0.375) * (t2 * t2);
    return {c, c * t, t * gamma, false};
  }
  const Scalar two_gamma = gamma + gamma;
  const Scalar root = math::sqrt(d * d + two_gamma * two_gamma);
  const Scalar abs_q = abs_d + root;
  const Scalar inv_w = Scalar(1) / math::sqrt((root + root) * abs_q);
  // t gamma = 2 gamma^2 / |q| when d >= 0, and -2 gamma^2 / |q| when d < 0.
  const Scalar t_gamma = (two_gamma * gamma) / abs_q;
  return {abs_q * inv_w, (d < Scalar(0) ? -two_gamma : two_gamma) * inv_w, d < Scalar(0) ? -t_gamma : t_gamma, false};
}

template <typename Scalar, int M, int N, int S>
void JacobiSvd<Scalar, M, N, S>::sort_and_normalize(Scalar scale) {
  Vector<Scalar, M> norm;
  for (int c = 0; c < M; ++c) norm(c) = b_.col(c).norm();
  // Selection sort, descending: M <= 6 here, bounded and branch-light.
  for (int c = 0; c < M - 1; ++c) {
    int largest = c;
    for (int k = c + 1; k < M; ++k) {
      if (norm(k) > norm(largest)) largest = k;
    }
    if (largest != c) {
      std::swap(norm(c), norm(largest));
      b_.col(c).swap(b_.col(largest));
      u_.col(c).swap(u_.col(largest));
    }
  }
  const Scalar threshold = norm(0) * lit<Scalar>(static_cast<double>(M > N ? M : N)) * math::epsilon<Scalar>();
  for (int c = 0; c < M; ++c) {
    // At most kMaxRank columns can be independent; the rest carry only rounding.
    if (c < kMaxRank && norm(c) > threshold) {
      basis().col(c) = b_.col(c).template head<N>() * (Scalar(1) / norm(c));
      rank_ = c + 1;
    } else {
      basis().col(c).setZero();
    }
    if (c < kMaxRank) sigma_(c) = norm(c) * scale;
  }
  rank_threshold_ = threshold * scale;
}

}  // namespace ntoa
