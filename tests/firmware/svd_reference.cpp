// SPDX-License-Identifier: Apache-2.0
// svd_reference.cpp - the Eigen side of the JacobiSvd tests (svd_reference.hpp), compiled once: Eigen's
// dynamic-size JacobiSVD in double and float and the long-double Moore-Penrose checks.
#include <Eigen/SVD>  // before the header: CppUTest's leak-detection macros redefine new

#include "svd_reference.hpp"

namespace ntoa::test::svd {
namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

long double relative(const LongMatrix& residual, const LongMatrix& reference) {
  const long double scale = reference.norm();
  return scale > 0 ? residual.norm() / scale : residual.norm();
}

}  // namespace

PenroseResiduals penrose(const Eigen::MatrixXd& j_in, const Eigen::MatrixXd& x_in) {
  const LongMatrix j = j_in.cast<long double>();
  const LongMatrix x = x_in.cast<long double>();
  const LongMatrix jx = j * x;
  const LongMatrix xj = x * j;
  PenroseResiduals r;
  r.jxj = relative(jx * j - j, j);
  r.xjx = relative(xj * x - x, x);
  r.jx_sym = relative(jx.transpose() - jx, jx);
  r.xj_sym = relative(xj.transpose() - xj, xj);
  return r;
}

Eigen::VectorXd eigen_singular_values(const Eigen::MatrixXd& j) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.singularValues();
}

template <typename Scalar>
Eigen::MatrixXd eigen_pseudoinverse(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& j, Scalar threshold) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::JacobiSVD<Matrix> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(threshold);
  const Matrix x = svd.solve(Matrix::Identity(j.rows(), j.rows()));
  return x.template cast<double>();
}

template Eigen::MatrixXd eigen_pseudoinverse<double>(const Eigen::MatrixXd&, double);
template Eigen::MatrixXd eigen_pseudoinverse<float>(const Eigen::MatrixXf&, float);

}  // namespace ntoa::test::svd
