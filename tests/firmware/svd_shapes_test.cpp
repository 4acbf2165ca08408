// SPDX-License-Identifier: Apache-2.0
// JacobiSvd against Eigen's JacobiSVD on the square (6 x 6, 3 x 3) and tall (6 x 3) shapes, in double.
#include "svd_reference.hpp"

using namespace ntoa::test::svd;

TEST_GROUP(JacobiSvdShapes){};

TEST(JacobiSvdShapes, Double6x6And3x3) {
  const SvdReport a = run_against_eigen<double, 6, 6>(kMatricesPerShape / 5, 1e-8, 1e3, 3);
  const SvdReport b = run_against_eigen<double, 3, 3>(kMatricesPerShape / 5, 1e-8, 1e3, 4);
  print_report<double, 6, 6>("6x6 double", a);
  print_report<double, 3, 3>("3x3 double", b);
  CHECK(a.ours.worst() < 1e-12L);
  CHECK(b.ours.worst() < 1e-12L);
  CHECK(a.ours_per_eps_cond < 10.0L);
  CHECK(b.ours_per_eps_cond < 10.0L);
}

// More rows than columns: M columns of J^T of length N < M. Must stay in bounds and give rank <= N.
TEST(JacobiSvdShapes, TallMatricesStayInBounds) {
  const SvdReport r = run_against_eigen<double, 6, 3>(kMatricesPerShape / 5, 1e-8, 1e3, 5);
  print_report<double, 6, 3>("6x3 double", r);
  CHECK(r.ours.worst() < 1e-12L);
  CHECK(r.ours_per_eps_cond < 10.0L);
  LONGS_EQUAL(0, r.rank_mismatches);
  ntoa::JacobiSvd<double, 6, 3> svd;
  svd.compute(Eigen::Matrix<double, 6, 3>::Random());
  CHECK(svd.rank() <= 3);
  for (int k = 3; k < 6; ++k) DOUBLES_EQUAL(0.0, svd.singular_values()(k), 0.0);
}
