// SPDX-License-Identifier: Apache-2.0
// ntoa/linalg/pseudoinverse.hpp - the pseudoinverse J^+ of eq. (5)-(6) and the null-space projection
// (I - J^+ J) z = V_N V_N^T z of eq. (6), both from a JacobiSvd and without forming N x N products.
//
// J^+ y = V_r S_r^-1 U_r^T y over the singular values above the SVD's rank threshold (truncation).
// Damped variant (damping lambda > 0): sigma / (sigma^2 + lambda^2) instead of 1 / sigma, which bounds
// |J^+ y| by |y| / (2 lambda) near singularities at the cost of a task error there.
#pragma once

#include "ntoa/linalg/jacobi_svd.hpp"

namespace ntoa {

template <typename Scalar, int M, int N, int S>
Scalar inverse_singular_value(const JacobiSvd<Scalar, M, N, S>& svd, int k, Scalar damping) {
  const Scalar sigma = svd.singular_values()(k);
  if (damping > Scalar(0)) return sigma / (sigma * sigma + damping * damping);
  return Scalar(1) / sigma;
}

// x = J^+ y (N-vector). Only the first rank() singular triplets take part.
template <typename Scalar, int M, int N, int S>
Vector<Scalar, N> apply_pseudoinverse(const JacobiSvd<Scalar, M, N, S>& svd, const Vector<Scalar, M>& y,
                                      Scalar damping = Scalar(0)) {
  Vector<Scalar, N> x = Vector<Scalar, N>::Zero();
  for (int k = 0; k < svd.rank(); ++k) {
    const Scalar coefficient = svd.left_vectors().col(k).dot(y) * inverse_singular_value(svd, k, damping);
    x += coefficient * svd.row_basis().col(k);
  }
  return x;
}

// The N x M matrix J^+ itself (for tests, reports and peers; the control step uses apply_pseudoinverse).
template <typename Scalar, int M, int N, int S>
Matrix<Scalar, N, M> pseudoinverse(const JacobiSvd<Scalar, M, N, S>& svd, Scalar damping = Scalar(0)) {
  Matrix<Scalar, N, M> pinv = Matrix<Scalar, N, M>::Zero();
  for (int k = 0; k < svd.rank(); ++k) {
    pinv += (svd.row_basis().col(k) * inverse_singular_value(svd, k, damping)) * svd.left_vectors().col(k).transpose();
  }
  return pinv;
}

// V_N V_N^T z = z - V_r (V_r^T z): the component of z in the null space of J (eq. 6's sum over V_Ni).
template <typename Scalar, int M, int N, int S>
Vector<Scalar, N> project_onto_null_space(const JacobiSvd<Scalar, M, N, S>& svd, const Vector<Scalar, N>& z) {
  Vector<Scalar, N> projected = z;
  for (int k = 0; k < svd.rank(); ++k) {
    const Vector<Scalar, N> v = svd.row_basis().col(k);
    projected -= v.dot(projected) * v;  // modified Gram-Schmidt: robust to a basis orthogonal to rounding only
  }
  return projected;
}

}  // namespace ntoa
