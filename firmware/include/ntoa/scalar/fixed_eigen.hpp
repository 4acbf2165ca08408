// SPDX-License-Identifier: Apache-2.0
// ntoa/scalar/fixed_eigen.hpp - Eigen integration of the Q-format scalar: NumTraits, so that fixed-size
// Eigen matrices of Fixed<F> work in the same templates as float and double. Eigen reaches abs and sqrt
// through argument-dependent lookup (ntoa::abs, ntoa::sqrt).
#pragma once

#include <Eigen/Core>

#include "ntoa/scalar/fixed_math.hpp"

namespace Eigen {

template <int F>
struct NumTraits<ntoa::Fixed<F>> : GenericNumTraits<ntoa::Fixed<F>> {
  using Q = ntoa::Fixed<F>;
  using Real = Q;
  using NonInteger = Q;
  using Nested = Q;
  using Literal = Q;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 2,
    MulCost = 8,
  };
  static inline Q epsilon() { return Q::epsilon(); }
  static inline Q dummy_precision() { return Q::from_raw(std::int64_t{1} << (F / 2)); }
  static inline Q highest() { return Q::max(); }
  static inline Q lowest() { return Q::lowest(); }
  static inline int digits10() { return static_cast<int>(F * 0.30103); }
  static inline Q infinity() { return Q::max(); }
  static inline Q quiet_NaN() { return Q(0); }
};

}  // namespace Eigen
