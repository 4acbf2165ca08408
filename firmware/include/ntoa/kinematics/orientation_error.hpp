// SPDX-License-Identifier: Apache-2.0
// ntoa/kinematics/orientation_error.hpp - the orientation part of a pose task (the m = 6 task; the
// paper's eq. 5-6 with the task extended by orientation): unit quaternions, the quaternion of a rotation
// matrix, and the orientation error
//   e_o = 2 sgn(w_e) vec(q_e),  q_e = q(R) * conj(q_d)
// the rotation that takes the desired orientation to the current one, expressed in the world (for small
// angles its axis times its angle). With omega = omega_d - kP e_o the error decays like a position error.
#pragma once

#include "ntoa/scalar/types.hpp"

namespace ntoa {

// w + x i + y j + z k.
template <typename Scalar>
struct UnitQuaternion {
  Scalar w = Scalar(1);
  Scalar x{};
  Scalar y{};
  Scalar z{};

  Vector3<Scalar> vec() const { return Vector3<Scalar>(x, y, z); }
  Scalar squared_norm() const { return w * w + x * x + y * y + z * z; }
  bool is_finite() const {
    return math::is_finite(w) && math::is_finite(x) && math::is_finite(y) && math::is_finite(z);
  }
  // Finite and of unit length to within 1e-3 (a quaternion sent as four numbers; the error formula
  // assumes unit length).
  bool is_valid() const { return is_finite() && math::abs(squared_norm() - Scalar(1)) <= lit<Scalar>(1e-3); }
};

// A quaternion given in double (a reference computed on the host or at start-up) in another scalar type.
template <typename To>
UnitQuaternion<To> quaternion_cast(const UnitQuaternion<double>& q) {
  return {lit<To>(q.w), lit<To>(q.x), lit<To>(q.y), lit<To>(q.z)};
}

// a * conj(b).
template <typename Scalar>
UnitQuaternion<Scalar> times_conjugate(const UnitQuaternion<Scalar>& a, const UnitQuaternion<Scalar>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z, -a.w * b.x + a.x * b.w - a.y * b.z + a.z * b.y,
          -a.w * b.y + a.x * b.z + a.y * b.w - a.z * b.x, -a.w * b.z - a.x * b.y + a.y * b.x + a.z * b.w};
}

// The unit quaternion of a rotation matrix (Shepperd's method: from the largest of w^2, x^2, y^2, z^2,
// one square root and one quotient, accurate at every angle). Sign: w >= 0 when w is the largest.
template <typename Scalar>
UnitQuaternion<Scalar> quaternion_of(const Matrix3<Scalar>& r) {
  const Scalar trace = r(0, 0) + r(1, 1) + r(2, 2);
  int k = -1;  // -1: the trace is the largest
  Scalar largest = trace;
  for (int i = 0; i < 3; ++i) {
    if (r(i, i) > largest) {
      largest = r(i, i);
      k = i;
    }
  }
  UnitQuaternion<Scalar> q;
  if (k < 0) {
    const Scalar s = math::sqrt(Scalar(1) + trace);  // 2 |w|
    const Scalar f = lit<Scalar>(0.5) / s;
    q = {lit<Scalar>(0.5) * s, (r(2, 1) - r(1, 2)) * f, (r(0, 2) - r(2, 0)) * f, (r(1, 0) - r(0, 1)) * f};
    return q;
  }
  const int i = k, j = (k + 1) % 3, m = (k + 2) % 3;
  const Scalar s = math::sqrt(Scalar(1) + r(i, i) - r(j, j) - r(m, m));  // 2 |q_i|
  const Scalar f = lit<Scalar>(0.5) / s;
  Scalar v[3];
  v[i] = lit<Scalar>(0.5) * s;
  v[j] = (r(j, i) + r(i, j)) * f;
  v[m] = (r(m, i) + r(i, m)) * f;
  return {(r(m, j) - r(j, m)) * f, v[0], v[1], v[2]};
}

// e_o of the header: zero when the orientations agree, |e_o| = 2 sin(angle / 2) along the axis.
template <typename Scalar>
Vector3<Scalar> orientation_error(const Matrix3<Scalar>& current, const UnitQuaternion<Scalar>& desired) {
  const UnitQuaternion<Scalar> e = times_conjugate(quaternion_of(current), desired);
  const Scalar two = e.w < Scalar(0) ? Scalar(-2) : Scalar(2);  // the shorter of the two ways round
  return two * e.vec();
}

}  // namespace ntoa
