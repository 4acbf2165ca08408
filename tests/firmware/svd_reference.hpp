// SPDX-License-Identifier: Apache-2.0
// svd_reference.hpp - what the JacobiSvd tests share (svd_test.cpp, svd_shapes_test.cpp, svd_float_test.cpp:
// one translation unit per group, so the build compiles them side by side): random, near-singular,
// rank-deficient and badly scaled matrices, JacobiSvd and the pseudoinverse run against Eigen's JacobiSVD,
// and the four Moore-Penrose conditions checked in long double so the check itself adds no rounding.
// Eigen's SVD and the long-double checks are compiled once, in svd_reference.cpp: each test translation
// unit instantiates only our fixed-size JacobiSvd.
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <limits>

#include "ntoa/linalg/pseudoinverse.hpp"
#include "random_matrices.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

namespace ntoa::test::svd {

struct PenroseResiduals {
  long double jxj = 0, xjx = 0, jx_sym = 0, xj_sym = 0;
  long double worst() const { return std::max(std::max(jxj, xjx), std::max(jx_sym, xj_sym)); }
  void keep_worst(const PenroseResiduals& o) {
    jxj = std::max(jxj, o.jxj);
    xjx = std::max(xjx, o.xjx);
    jx_sym = std::max(jx_sym, o.jx_sym);
    xj_sym = std::max(xj_sym, o.xj_sym);
  }
};

// The four conditions J X J = J, X J X = X, (J X)^T = J X, (X J)^T = X J, each relative to its reference,
// evaluated in long double (every float and double converts to it exactly).
PenroseResiduals penrose(const Eigen::MatrixXd& j, const Eigen::MatrixXd& x);

// Eigen's JacobiSVD of j in double: its singular values, largest first.
Eigen::VectorXd eigen_singular_values(const Eigen::MatrixXd& j);

// Eigen's JacobiSVD in Scalar (float or double) with the threshold set relative to the largest singular
// value, as setThreshold takes it: the pseudoinverse it solves for, in double.
template <typename Scalar>
Eigen::MatrixXd eigen_pseudoinverse(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& j, Scalar threshold);

enum class Family { uniform, near_singular, rank_deficient, badly_scaled, graded, count };

template <int M, int N>
Eigen::Matrix<double, M, N> make_matrix(ntoa::test::Random& rng, Family family, double smallest_ratio) {
  constexpr int K = M < N ? M : N;
  Eigen::Matrix<double, K, 1> sigma;
  switch (family) {
    case Family::uniform: return rng.uniform_matrix<M, N>();
    case Family::near_singular:
      for (int k = 0; k < K; ++k) sigma(k) = rng.uniform(0.1, 1.0);
      sigma(0) = 1.0;
      sigma(K - 1) = std::pow(10.0, rng.uniform(std::log10(smallest_ratio), -1.0));  // log-uniform
      return rng.with_spectrum<M, N>(sigma);
    case Family::rank_deficient: {
      for (int k = 0; k < K; ++k) sigma(k) = rng.uniform(0.1, 1.0);
      sigma(0) = 1.0;
      const int zeros = rng.integer(1, K);
      for (int k = K - zeros; k < K; ++k) sigma(k) = 0.0;
      return rng.with_spectrum<M, N>(sigma);
    }
    case Family::badly_scaled: return rng.uniform_matrix<M, N>() * std::pow(10.0, rng.integer(-30, 30));
    case Family::graded:
      for (int k = 0; k < K; ++k) sigma(k) = std::pow(10.0, -k * rng.uniform(0.0, -std::log10(smallest_ratio) / K));
      return rng.with_spectrum<M, N>(sigma);
    default: return Eigen::Matrix<double, M, N>::Zero();
  }
}

struct SvdReport {
  int worst_sweeps = 0;
  int capped = 0;
  int rank_mismatches = 0;
  double worst_sigma_error = 0;  // |sigma - sigma_eigen| / sigma_max
  // Penrose residuals of matrices whose kept singular values span a condition number <= the bound.
  PenroseResiduals ours, eigen;
  // Over all matrices: worst residual / (eps * condition number). Every backward-stable pseudoinverse
  // has residuals of order eps * cond; this ratio shows ours stays at that floor, like Eigen's.
  long double ours_per_eps_cond = 0, eigen_per_eps_cond = 0;
  long double worst_condition = 0;
};

// Runs `count` matrices of every family through JacobiSvd<Scalar, M, N> and Eigen (double reference).
template <typename Scalar, int M, int N>
SvdReport run_against_eigen(int count, double smallest_ratio, double condition_bound, std::uint64_t seed) {
  const auto eps = static_cast<long double>(std::numeric_limits<Scalar>::epsilon());
  ntoa::test::Random rng(seed);
  SvdReport report;
  ntoa::JacobiSvd<Scalar, M, N> svd;
  for (int i = 0; i < count; ++i) {
    const auto family = static_cast<Family>(i % static_cast<int>(Family::count));
    // The matrix is rounded to Scalar first; the reference decomposes that rounded matrix in double.
    const Eigen::Matrix<Scalar, M, N> j = make_matrix<M, N>(rng, family, smallest_ratio).template cast<Scalar>();
    const Eigen::Matrix<double, M, N> jd = j.template cast<double>();
    const ntoa::SvdStatus status = svd.compute(j);
    report.worst_sweeps = std::max(report.worst_sweeps, svd.sweeps());
    if (status == ntoa::SvdStatus::sweep_cap_reached) ++report.capped;
    CHECK_TRUE(status != ntoa::SvdStatus::invalid_input);
    CHECK_TRUE((svd.sweeps() <= ntoa::JacobiSvd<Scalar, M, N>::kSweepCap));

    const Eigen::VectorXd ref_sigma = eigen_singular_values(jd);
    const double sigma_max = ref_sigma(0);
    int ref_rank = 0;
    for (Eigen::Index k = 0; k < ref_sigma.size(); ++k) {
      const double err = std::abs(ntoa::to_double(svd.singular_values()(k)) - ref_sigma(k));
      report.worst_sigma_error = std::max(report.worst_sigma_error, sigma_max > 0 ? err / sigma_max : err);
      // Singular values far from our rank threshold must be classified the same way.
      const double thr = ntoa::to_double(svd.rank_threshold());
      if (ref_sigma(k) > 10 * thr)
        ++ref_rank;
      else if (ref_sigma(k) > 0.1 * thr)
        ref_rank = -1000;  // ambiguous, skip the rank check
    }
    if (ref_rank >= 0 && ref_rank != svd.rank()) ++report.rank_mismatches;

    // Eigen in the same scalar type and with the same truncation threshold: the accuracy peer.
    const Scalar peer_threshold =
        svd.rank_threshold() / std::max(svd.singular_values()(0), std::numeric_limits<Scalar>::min());
    const PenroseResiduals ours = penrose(jd, ntoa::pseudoinverse(svd).template cast<double>());
    const PenroseResiduals theirs = penrose(jd, eigen_pseudoinverse<Scalar>(j, peer_threshold));
    const long double condition =
        svd.rank() > 0 ? static_cast<long double>(svd.singular_values()(0) / svd.singular_values()(svd.rank() - 1))
                       : 1.0L;
    report.worst_condition = std::max(report.worst_condition, condition);
    report.ours_per_eps_cond = std::max(report.ours_per_eps_cond, ours.worst() / (eps * condition));
    report.eigen_per_eps_cond = std::max(report.eigen_per_eps_cond, theirs.worst() / (eps * condition));
    if (condition <= static_cast<long double>(condition_bound)) {
      report.ours.keep_worst(ours);
      report.eigen.keep_worst(theirs);
    }
  }
  return report;
}

template <typename Scalar, int M, int N>
void print_report(const char* name, const SvdReport& r) {
  std::printf(
      "\n  svd %s: worst sweeps %d (cap %d), capped %d, rank mismatches %d, sigma err %.2e\n"
      "    Penrose (cond <= bound) ours [%.2Le %.2Le %.2Le %.2Le] eigen worst %.2Le\n"
      "    all matrices (cond up to %.1Le): residual / (eps cond) ours %.2Lf eigen %.2Lf",
      name, r.worst_sweeps, ntoa::JacobiSvd<Scalar, M, N>::kSweepCap, r.capped, r.rank_mismatches, r.worst_sigma_error,
      r.ours.jxj, r.ours.xjx, r.ours.jx_sym, r.ours.xj_sym, r.eigen.worst(), r.worst_condition, r.ours_per_eps_cond,
      r.eigen_per_eps_cond);
}

constexpr int kMatricesPerShape = 10000;

}  // namespace ntoa::test::svd
