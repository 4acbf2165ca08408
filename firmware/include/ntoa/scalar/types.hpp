// ntoa/scalar/types.hpp - fixed-size Eigen aliases used across the firmware. Every matrix has its
// dimensions in the type, so nothing in the control step can allocate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "ntoa/scalar/scalar_traits.hpp"

namespace ntoa {

template <typename Scalar, int Rows, int Cols>
using Matrix = Eigen::Matrix<Scalar, Rows, Cols>;
template <typename Scalar, int Rows>
using Vector = Eigen::Matrix<Scalar, Rows, 1>;
template <typename Scalar>
using Vector3 = Vector<Scalar, 3>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

// True when every coefficient is finite (no NaN, no Inf), through ScalarTraits.
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  using Scalar = typename Derived::Scalar;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!math::is_finite<Scalar>(m(r, c))) return false;
    }
  }
  return true;
}

}  // namespace ntoa
