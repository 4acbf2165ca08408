// ntoa/linalg/jacobi_svd.hpp - bounded-iteration one-sided (Hestenes) Jacobi SVD, J = U S V_r^T.
// It supplies the V of the paper's eq. (6): the row-space basis V_r (the first rank columns of V);
// the null-space basis V_N = [V_{r+1} .. V_n] of eq. (6) is its orthogonal complement.
//
// The rotations act on the M columns of J^T (each of length N): for the 3x7 position Jacobian that is
// 3 column pairs per sweep instead of the 21 a one-sided sweep over J itself would need. The sweep
// count is capped at compile time (MaxSweeps), so the worst-case work of compute() is fixed.
#pragma once

#include <cstdint>

#include "ntoa/scalar/types.hpp"

namespace ntoa {

enum class SvdStatus : std::uint8_t {
  converged,          // every column pair orthogonal to the stopping tolerance
  sweep_cap_reached,  // MaxSweeps sweeps all still rotated; the result is usable but not certified
  invalid_input,      // NaN or Inf in J: nothing computed, rank 0, all outputs zero
};

constexpr const char* to_string(SvdStatus s) {
  switch (s) {
    case SvdStatus::converged: return "converged";
    case SvdStatus::sweep_cap_reached: return "sweep_cap_reached";
    case SvdStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

// Default cap: one-sided Jacobi converges quadratically; on >= 10,000 random, near-singular and
// rank-deficient 3x7 and 6x7 matrices the tests never needed more than the figure documented in
// docs/math.md, which is well below this cap.
constexpr int kDefaultSvdSweepCap = 12;

template <typename Scalar, int M, int N, int MaxSweeps = kDefaultSvdSweepCap>
class JacobiSvd {
  static_assert(M >= 1 && N >= 1, "JacobiSvd needs a non-empty matrix");
  static_assert(MaxSweeps >= 1, "JacobiSvd needs at least one sweep");

 public:
  static constexpr int kRows = M;
  static constexpr int kCols = N;
  static constexpr int kMaxRank = M < N ? M : N;
  static constexpr int kSweepCap = MaxSweeps;

  // Relative stopping tolerance on the cosine between two columns: sqrt(N) * eps, the rounding level of
  // a length-N dot product (a tighter test can stall on rounding and would then burn sweeps to the cap).
  static Scalar orthogonality_tolerance() {
    return math::sqrt(lit<Scalar>(static_cast<double>(N))) * math::epsilon<Scalar>();
  }

  SvdStatus compute(const Matrix<Scalar, M, N>& j);

  // Singular values, descending. Entries past kMaxRank are zero.
  const Vector<Scalar, M>& singular_values() const { return sigma_; }
  // Column k is the unit right singular vector v_k for k < rank(), zero otherwise (N x M).
  const Matrix<Scalar, N, M>& row_basis() const { return v_; }
  // Left singular vectors U (M x M, orthogonal), columns in the order of singular_values().
  const Matrix<Scalar, M, M>& left_vectors() const { return u_; }
  int rank() const { return rank_; }
  int sweeps() const { return sweeps_; }
  SvdStatus status() const { return status_; }
  // Singular values at or below this are treated as zero: sigma_max * max(M, N) * eps.
  Scalar rank_threshold() const { return rank_threshold_; }

 private:
  void clear();
  bool orthogonalize_pair(int i, int k, Scalar negligible_sq);
  void sort_and_normalize(Scalar scale);

  Matrix<Scalar, N, M> b_;  // J^T / scale, rotated until its columns are orthogonal: V_r * S / scale
  Matrix<Scalar, M, M> u_;
  Matrix<Scalar, N, M> v_;
  Vector<Scalar, M> sigma_;
  Scalar rank_threshold_{};
  int rank_ = 0;
  int sweeps_ = 0;
  SvdStatus status_ = SvdStatus::invalid_input;
};

template <typename Scalar, int M, int N, int S>
void JacobiSvd<Scalar, M, N, S>::clear() {
  b_.setZero();
  u_.setIdentity();
  v_.setZero();
  sigma_.setZero();
  rank_threshold_ = Scalar(0);
  rank_ = 0;
  sweeps_ = 0;
}

template <typename Scalar, int M, int N, int S>
SvdStatus JacobiSvd<Scalar, M, N, S>::compute(const Matrix<Scalar, M, N>& j) {
  clear();
  if (!all_finite(j)) return status_ = SvdStatus::invalid_input;

  // Scale so the largest entry is 1: squared norms can then neither overflow nor underflow.
  const Scalar scale = j.cwiseAbs().maxCoeff();
  if (!(scale > Scalar(0))) return status_ = SvdStatus::converged;  // J = 0: rank 0
  b_ = j.transpose() / scale;

  // A column whose squared norm is below eps^2 * ||B||_F^2 is numerically zero and is not rotated.
  const Scalar eps = math::epsilon<Scalar>();
  const Scalar negligible_sq = eps * eps * b_.squaredNorm();

  status_ = SvdStatus::sweep_cap_reached;
  for (int sweep = 0; sweep < S; ++sweep) {
    bool rotated = false;
    for (int i = 0; i < M - 1; ++i) {
      for (int k = i + 1; k < M; ++k) rotated = orthogonalize_pair(i, k, negligible_sq) || rotated;
    }
    sweeps_ = sweep + 1;
    if (!rotated) {
      status_ = SvdStatus::converged;
      break;
    }
  }
  sort_and_normalize(scale);
  return status_;
}

// One Jacobi rotation making columns i and k of b_ orthogonal (Rutishauser's stable form).
// Returns false when the pair is already orthogonal to tolerance or one column is negligible.
template <typename Scalar, int M, int N, int S>
bool JacobiSvd<Scalar, M, N, S>::orthogonalize_pair(int i, int k, Scalar negligible_sq) {
  const Scalar alpha = b_.col(i).squaredNorm();
  const Scalar beta = b_.col(k).squaredNorm();
  if (alpha <= negligible_sq || beta <= negligible_sq) return false;
  const Scalar gamma = b_.col(i).dot(b_.col(k));
  if (math::abs(gamma) <= orthogonality_tolerance() * math::sqrt(alpha) * math::sqrt(beta)) return false;

  const Scalar zeta = (beta - alpha) / (Scalar(2) * gamma);
  const Scalar one(1);
  // For |zeta| beyond 1/eps the exact root 1/(|zeta| + sqrt(1 + zeta^2)) equals 1/(2|zeta|) to rounding,
  // and zeta^2 could overflow.
  const Scalar abs_t = math::abs(zeta) > one / math::epsilon<Scalar>()
                           ? one / (Scalar(2) * math::abs(zeta))
                           : one / (math::abs(zeta) + math::sqrt(one + zeta * zeta));
  const Scalar t = zeta < Scalar(0) ? -abs_t : abs_t;
  const Scalar c = one / math::sqrt(one + t * t);
  const Scalar s = c * t;

  for (int r = 0; r < N; ++r) {
    const Scalar bi = b_(r, i);
    const Scalar bk = b_(r, k);
    b_(r, i) = c * bi - s * bk;
    b_(r, k) = s * bi + c * bk;
  }
  for (int r = 0; r < M; ++r) {
    const Scalar ui = u_(r, i);
    const Scalar uk = u_(r, k);
    u_(r, i) = c * ui - s * uk;
    u_(r, k) = s * ui + c * uk;
  }
  return true;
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
      v_.col(c) = b_.col(c) / norm(c);
      rank_ = c + 1;
      sigma_(c) = norm(c) * scale;
    } else if (c < kMaxRank) {
      sigma_(c) = norm(c) * scale;
    }
  }
  rank_threshold_ = threshold * scale;
}

}  // namespace ntoa
