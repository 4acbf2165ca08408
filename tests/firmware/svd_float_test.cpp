// SPDX-License-Identifier: Apache-2.0
// JacobiSvd against Eigen's JacobiSVD in float, 3 x 7 and 6 x 7: Penrose residuals within 1e-5.
#include "svd_reference.hpp"

using namespace ntoa::test::svd;

TEST_GROUP(JacobiSvdFloat){};

TEST(JacobiSvdFloat, Float3x7PenroseWithin1e5) {
  const SvdReport r = run_against_eigen<float, 3, 7>(kMatricesPerShape, 1e-4, 10, 6);
  print_report<float, 3, 7>("3x7 float", r);
  LONGS_EQUAL(0, r.capped);
  CHECK(r.worst_sigma_error < 1e-6);
  CHECK(r.ours.worst() < 1e-5L);
  CHECK(r.ours_per_eps_cond < 10.0L);
}

TEST(JacobiSvdFloat, Float6x7PenroseWithin1e5) {
  const SvdReport r = run_against_eigen<float, 6, 7>(kMatricesPerShape, 1e-4, 10, 7);
  print_report<float, 6, 7>("6x7 float", r);
  LONGS_EQUAL(0, r.capped);
  CHECK(r.worst_sigma_error < 1e-6);
  CHECK(r.ours.worst() < 1e-5L);
  CHECK(r.ours_per_eps_cond < 10.0L);
}
