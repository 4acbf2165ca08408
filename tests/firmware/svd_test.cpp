// SPDX-License-Identifier: Apache-2.0
// JacobiSvd and the pseudoinverse against Eigen's JacobiSVD: 3 x 7 and 6 x 7 in double (singular values,
// Moore-Penrose conditions), the sweep cap, invalid input, extreme entries, the null-space projection and
// the damped pseudoinverse. The other shapes and float: svd_shapes_test.cpp, svd_float_test.cpp.
#include "svd_reference.hpp"

using namespace ntoa::test::svd;

TEST_GROUP(JacobiSvd){};

// Penrose residuals of every computed pseudoinverse (ours and Eigen's alike) grow as ~3 eps cond(J):
// the 1e-12 bound is asserted for cond <= 1e3, the eps * cond law for all matrices up to cond 1e8.
TEST(JacobiSvd, Double3x7MatchesEigenAndPenroseWithin1e12) {
  const SvdReport r = run_against_eigen<double, 3, 7>(kMatricesPerShape, 1e-8, 1e3, 1);
  print_report<double, 3, 7>("3x7 double", r);
  LONGS_EQUAL(0, r.capped);
  LONGS_EQUAL(0, r.rank_mismatches);
  CHECK(r.worst_sigma_error < 1e-13);
  CHECK(r.ours.worst() < 1e-12L);
  CHECK(r.ours_per_eps_cond < 10.0L);
}

TEST(JacobiSvd, Double6x7MatchesEigenAndPenroseWithin1e12) {
  const SvdReport r = run_against_eigen<double, 6, 7>(kMatricesPerShape, 1e-8, 1e3, 2);
  print_report<double, 6, 7>("6x7 double", r);
  LONGS_EQUAL(0, r.capped);
  LONGS_EQUAL(0, r.rank_mismatches);
  CHECK(r.worst_sigma_error < 1e-13);
  CHECK(r.ours.worst() < 1e-12L);
  CHECK(r.ours_per_eps_cond < 10.0L);
}

TEST(JacobiSvd, SubnormalAndHugeEntriesGiveFiniteSingularValues) {
  // Found by the step fuzzer: a matrix whose largest entry is subnormal overflowed 1 / scale (NaN out).
  for (const double entry : {2.4261e-319, 4.9e-324, 1e-310, 1e300, -1.7e308}) {
    Eigen::Matrix<double, 3, 7> j = Eigen::Matrix<double, 3, 7>::Zero();
    j(0, 0) = entry;
    j(2, 5) = entry / 2;
    ntoa::JacobiSvd<double, 3, 7> svd;
    CHECK_TRUE(svd.compute(j) == ntoa::SvdStatus::converged);
    DOUBLES_EQUAL(std::fabs(entry), svd.singular_values()(0), 1e-15 * std::fabs(entry));
    DOUBLES_EQUAL(std::fabs(entry) / 2, svd.singular_values()(1), 1e-15 * std::fabs(entry));
    DOUBLES_EQUAL(0.0, svd.singular_values()(2), 0.0);
  }
  // Singular values beyond double's range (two entries of 1.47e308 in one column): invalid, never Inf.
  Eigen::Matrix<double, 3, 7> j = Eigen::Matrix<double, 3, 7>::Zero();
  j(0, 2) = -1.47e308;
  j(1, 2) = 1.47e308;
  ntoa::JacobiSvd<double, 3, 7> svd;
  CHECK_TRUE(svd.compute(j) == ntoa::SvdStatus::invalid_input);
  CHECK_TRUE(ntoa::all_finite(svd.singular_values()));
}

TEST(JacobiSvd, NanAndInfReturnInvalidAtOnce) {
  ntoa::JacobiSvd<double, 3, 7> svd;
  Eigen::Matrix<double, 3, 7> j = Eigen::Matrix<double, 3, 7>::Random();
  j(1, 4) = std::numeric_limits<double>::quiet_NaN();
  CHECK_TRUE(svd.compute(j) == ntoa::SvdStatus::invalid_input);
  LONGS_EQUAL(0, svd.sweeps());
  LONGS_EQUAL(0, svd.rank());
  j(1, 4) = std::numeric_limits<double>::infinity();
  CHECK_TRUE(svd.compute(j) == ntoa::SvdStatus::invalid_input);
  CHECK_TRUE(ntoa::pseudoinverse(svd).isZero(0.0));
}

TEST(JacobiSvd, ZeroMatrixHasRankZero) {
  ntoa::JacobiSvd<double, 3, 7> svd;
  CHECK_TRUE(svd.compute(Eigen::Matrix<double, 3, 7>::Zero()) == ntoa::SvdStatus::converged);
  LONGS_EQUAL(0, svd.rank());
  const ntoa::Vector<double, 7> z = ntoa::Vector<double, 7>::Ones();
  CHECK_TRUE(ntoa::project_onto_null_space(svd, z).isApprox(z));
}

TEST(JacobiSvd, HugeAndTinyEntriesDoNotOverflow) {
  ntoa::JacobiSvd<double, 3, 7> svd;
  const Eigen::Matrix<double, 3, 7> base = Eigen::Matrix<double, 3, 7>::Random();
  for (double scale : {1e-300, 1e300}) {
    CHECK_TRUE(svd.compute(base * scale) == ntoa::SvdStatus::converged);
    LONGS_EQUAL(3, svd.rank());
    CHECK_TRUE(ntoa::all_finite(ntoa::pseudoinverse(svd)));
  }
}

// A cap of one sweep cannot orthogonalise a generic matrix: the status must say so.
TEST(JacobiSvd, CapIsReportedWhenHit) {
  ntoa::JacobiSvd<double, 6, 7, 1> svd;
  CHECK_TRUE(svd.compute(Eigen::Matrix<double, 6, 7>::Random()) == ntoa::SvdStatus::sweep_cap_reached);
  LONGS_EQUAL(1, svd.sweeps());
}

TEST(JacobiSvd, NullSpaceProjectionIsAnnihilatedByJ) {
  ntoa::test::Random rng(11);
  ntoa::JacobiSvd<double, 3, 7> svd;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix<double, 3, 7> j = rng.uniform_matrix<3, 7>();
    svd.compute(j);
    const ntoa::Vector<double, 7> z = rng.uniform_matrix<7, 1>();
    const ntoa::Vector<double, 7> pz = ntoa::project_onto_null_space(svd, z);
    CHECK((j * pz).norm() < 1e-14 * z.norm());
    // Idempotent: projecting twice changes nothing.
    CHECK((ntoa::project_onto_null_space(svd, pz) - pz).norm() < 1e-14 * z.norm());
    // Equal to (I - J^+ J) z.
    CHECK((pz - (z - ntoa::pseudoinverse(svd) * (j * z))).norm() < 1e-13 * z.norm());
  }
}

TEST(JacobiSvd, DampedPseudoinverseIsBoundedNearSingularity) {
  ntoa::test::Random rng(12);
  ntoa::JacobiSvd<double, 3, 7> svd;
  Eigen::Matrix<double, 3, 1> sigma(1.0, 0.5, 1e-9);
  svd.compute(rng.with_spectrum<3, 7>(sigma));
  const double lambda = 0.01;
  const Eigen::Vector3d y = Eigen::Vector3d::Ones();
  // |J^+_damped y| <= |y| / (2 lambda)
  CHECK(ntoa::apply_pseudoinverse(svd, y, lambda).norm() <= y.norm() / (2 * lambda) * (1 + 1e-12));
  CHECK(ntoa::apply_pseudoinverse(svd, y).norm() > 1e6);
}
