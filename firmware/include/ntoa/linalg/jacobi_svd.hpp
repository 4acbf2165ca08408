// SPDX-License-Identifier: Apache-2.0
// ntoa/linalg/jacobi_svd.hpp - bounded-iteration one-sided (Hestenes) Jacobi SVD, J = U S V_r^T.
// It supplies the V of the paper's eq. (6): the row-space basis V_r (the first rank columns of V);
// the null-space basis V_N = [V_{r+1} .. V_n] of eq. (6) is its orthogonal complement.
//
// The rotations act on the M columns of J^T (each of length N): for the 3x7 position Jacobian that is
// 3 column pairs per sweep instead of the 21 a one-sided sweep over J itself would need. The sweep
// count is capped at compile time (MaxSweeps), so the worst-case work of compute() is fixed.
//
// update() starts from the previous call's left vectors instead of the identity (a control loop's J moves
// little between steps): the rotations left to do then have small angles, which take the cheap path of
// orthogonalize_pair. The carried vectors are re-orthonormalised by one Newton-Schulz step first, so
// rounding cannot accumulate in them over a long run.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <type_traits>

#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa {

enum class SvdStatus : std::uint8_t {
  converged,          // every column pair orthogonal to the stopping tolerance
  sweep_cap_reached,  // MaxSweeps sweeps all still rotated; the result is usable but not certified
  invalid_input,      // NaN or Inf in J: nothing computed, rank 0, all outputs zero
  count
};

inline constexpr EnumNames<SvdStatus> kSvdStatusNames{{"converged", "sweep_cap_reached", "invalid_input"}};
static_assert(names_complete(kSvdStatusNames), "every SvdStatus has a name");
constexpr const char* to_string(SvdStatus s) { return enum_name(s, kSvdStatusNames); }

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

  // Stopping test on the cosine between two columns: |cos| <= sqrt(N) * eps, the rounding level of a
  // length-N dot product (a tighter test can stall on rounding and would then burn sweeps to the cap).
  // Kept squared, N * eps^2, so the test needs no square root.
  static Scalar orthogonality_tolerance_sq() {
    return lit<Scalar>(static_cast<double>(N)) * math::epsilon<Scalar>() * math::epsilon<Scalar>();
  }
  // |gamma| <= sqrt(N) eps sqrt(alpha beta). With an exponent, squared: gamma^2 <= N eps^2 alpha beta
  // (alpha, beta <= N after scaling: no overflow). In fixed point eps^2 and gamma^2 vanish below one
  // ulp, so the test keeps its square roots there, and the rounding of a fixed-point dot product is
  // absolute (up to N/2 ulp), so it also accepts |gamma| <= N eps (1 + sqrt(alpha beta)).
  static bool is_orthogonal(Scalar alpha, Scalar beta, Scalar gamma) {
    if constexpr (ScalarTraits<Scalar>::kHasExponent) {
      return gamma * gamma <= orthogonality_tolerance_sq() * (alpha * beta);
    } else {
      return abs_within_ulps_of_geometric_mean(gamma, alpha, beta, static_cast<std::uint32_t>(N));  // no sqrt
    }
  }

  // Factorises j from scratch.
  SvdStatus compute(const Matrix<Scalar, M, N>& j) { return factorize(j, false); }
  // Factorises j starting from the left vectors of the last call (from scratch if there is none usable).
  SvdStatus update(const Matrix<Scalar, M, N>& j) { return factorize(j, has_factor_); }
  // The next update() starts from scratch.
  void restart() { has_factor_ = false; }

  // Singular values, descending. Entries past kMaxRank are zero.
  const Vector<Scalar, M>& singular_values() const { return sigma_; }
  // Column k is the unit right singular vector v_k for k < rank(), zero otherwise (N x M).
  const Matrix<Scalar, N, M>& row_basis() const {
    if constexpr (kBasisInPlace) {
      return b_;
    } else {
      return v_;
    }
  }
  // Left singular vectors U (M x M, orthogonal), columns in the order of singular_values().
  const Matrix<Scalar, M, M>& left_vectors() const { return u_; }
  int rank() const { return rank_; }
  int sweeps() const { return sweeps_; }
  SvdStatus status() const { return status_; }
  // Singular values at or below this are treated as zero: sigma_max * max(M, N) * eps.
  Scalar rank_threshold() const { return rank_threshold_; }

 private:
  SvdStatus factorize(const Matrix<Scalar, M, N>& j, bool warm);
  void start_from(const Matrix<Scalar, M, N>& j, Scalar scale, bool warm);
  void reorthonormalize_left_vectors();
  void clear();
  template <typename Mat>
  static void rotate_columns(Mat& m, int i, int k, Scalar c, Scalar s) {
    const typename Mat::ColXpr::PlainObject column_i = m.col(i);
    m.col(i) = c * column_i - s * m.col(k);
    m.col(k) = s * column_i + c * m.col(k);
  }
  // The rotation with c = 1 (small angles).
  template <typename Mat>
  static void rotate_columns_small_angle(Mat& m, int i, int k, Scalar s) {
    const typename Mat::ColXpr::PlainObject column_i = m.col(i);
    m.col(i) -= s * m.col(k);
    m.col(k) += s * column_i;
  }
  struct Rotation {
    Scalar c, s;
    Scalar moved;      // t gamma: the squared norm the rotation moves from column i to column k
    bool unit_cosine;  // c == 1: the cheaper rotation
  };
  static Rotation rotation_for(Scalar gamma, Scalar d);
  enum AngleRegime { kSmallAngle, kModerateAngle };
  // The largest power of two p with p^2 <= eps / 16 (small) or 5 p^7 <= eps / 16 (moderate): below it the
  // regime's truncation is below eps / 16 (rotation_for).
  static constexpr double angle_ratio_value(AngleRegime regime) {
    const double bound = to_double(math::epsilon<Scalar>()) / 16;
    double p = 1.0;
    while ((regime == kSmallAngle ? p * p : 5 * p * p * p * p * p * p * p) > bound) p *= 0.5;
    return p;
  }
  template <AngleRegime regime>
  static Scalar angle_ratio() {
    constexpr double kRatio = angle_ratio_value(regime);
    return lit<Scalar>(kRatio);
  }
  static bool finite_max_abs(const Matrix<Scalar, M, N>& j, Scalar& max_abs);
  bool orthogonalize_pair(int i, int k, Scalar negligible_sq, Vector<Scalar, M>& norm_sq);
  void sort_and_normalize(Scalar scale);

  // Columns padded with zero rows to an even length so that dot products and rotations vectorise (where
  // Eigen vectorises the scalar at all); the padding stays exactly zero under every rotation.
  static constexpr bool kVectorised = Eigen::internal::packet_traits<Scalar>::Vectorizable;
  static constexpr int kPadded = (N % 2 == 0 || !kVectorised) ? N : N + 1;
  Matrix<Scalar, kPadded, M> b_;  // J^T / scale, rotated until its columns are orthogonal: V_r * S / scale
  Matrix<Scalar, M, M> u_;
  // Unpadded columns are normalised in place, so b_ itself ends as V_r (no copy: 168 bytes of static RAM
  // less on a Cortex-M, where the controller's RAM budget is 4 KiB); padded ones are copied into v_.
  static constexpr bool kBasisInPlace = kPadded == N;
  struct NoSeparateBasis {};
  std::conditional_t<kBasisInPlace, NoSeparateBasis, Matrix<Scalar, N, M>> v_{};
  Matrix<Scalar, N, M>& basis() {
    if constexpr (kBasisInPlace) {
      return b_;
    } else {
      return v_;
    }
  }
  Vector<Scalar, M> sigma_;
  Scalar rank_threshold_{};
  int rank_ = 0;
  int sweeps_ = 0;
  SvdStatus status_ = SvdStatus::invalid_input;
  bool has_factor_ = false;  // u_ holds the left vectors of a factorisation (update() may start from them)
};

}  // namespace ntoa

#include "ntoa/linalg/jacobi_svd_impl.hpp"  // IWYU pragma: export
