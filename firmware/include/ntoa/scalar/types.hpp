// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/types.hpp - fixed-size Eigen aliases used across the firmware. Every matrix has its
// dimensions in the type, so nothing in the control step can allocate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <type_traits>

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

// A usable radius or margin: finite and >= 0 (NaN fails both tests).
template <typename Scalar>
bool is_finite_non_negative(Scalar x) {
  return math::is_finite(x) && x >= Scalar(0);
}

// Element-wise conversion to another scalar type, through double. For configuration and the host side
// only: for a Q-format type it runs floating-point code, so a control step never calls it.
template <typename To, typename Derived>
Eigen::Matrix<To, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> scalar_cast(
    const Eigen::MatrixBase<Derived>& m) {
  Eigen::Matrix<To, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> out;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) out(r, c) = ScalarTraits<To>::from_double(to_double(m(r, c)));
  }
  return out;
}

template <typename To, typename From,
          typename = std::enable_if_t<!std::is_base_of_v<Eigen::EigenBase<From>, From>>>  // scalars only
To scalar_cast(From x) {
  return ScalarTraits<To>::from_double(to_double(x));
}

}  // namespace ntoa
