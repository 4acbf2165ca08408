// ntoa/kinematics/robot_model.hpp - a serial arm described by its standard Denavit-Hartenberg table
// (T_i = Rot_z(theta_i + offset_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)), its joint limits and the
// link segments (capsules) used for obstacle distances (the f(theta) of eq. 3 and the links of the escape velocity).
#pragma once

#include <array>

#include "ntoa/scalar/types.hpp"

namespace ntoa {

template <typename Scalar>
struct DhJoint {
  Scalar a_m;
  Scalar alpha_rad;
  Scalar d_m;
  Scalar theta_offset_rad;
  Scalar cos_alpha;  // cached: the twist is constant, so FK never evaluates its trigonometry
  Scalar sin_alpha;
};

template <typename Scalar>
DhJoint<Scalar> dh_joint(Scalar a_m, Scalar alpha_rad, Scalar d_m, Scalar theta_offset_rad = Scalar(0)) {
  return {a_m, alpha_rad, d_m, theta_offset_rad, math::cos(alpha_rad), math::sin(alpha_rad)};
}

// A link modelled as a segment rigidly attached to body `body` (0 = base, k = after joint k), with its
// two end points in that body's frame, and a radius (a capsule; 0: the paper's segments). A point on it is
// moved by joints 1..body only.
template <typename Scalar>
struct LinkSegment {
  int body = 0;
  Vector3<Scalar> from_local_m;
  Vector3<Scalar> to_local_m;
  Scalar radius_m{};
};

template <typename Scalar, int Joints, int Links>
struct RobotModel {
  using scalar_type = Scalar;
  static constexpr int kJoints = Joints;
  static constexpr int kLinks = Links;

  std::array<DhJoint<Scalar>, Joints> dh{};
  Vector<Scalar, Joints> joint_min_rad;
  Vector<Scalar, Joints> joint_max_rad;
  Vector<Scalar, Joints> joint_velocity_max_radps;  // symmetric limit |qd_i| <= max_i, applied after the scheme
  std::array<LinkSegment<Scalar>, Links> links{};

  // A model is usable when its numbers are finite, limits are ordered and velocity limits positive,
  // and every link refers to an existing body.
  bool is_valid() const {
    for (const auto& j : dh) {
      if (!math::is_finite(j.a_m) || !math::is_finite(j.alpha_rad) || !math::is_finite(j.d_m) ||
          !math::is_finite(j.theta_offset_rad)) {
        return false;
      }
    }
    if (!all_finite(joint_min_rad) || !all_finite(joint_max_rad) || !all_finite(joint_velocity_max_radps)) {
      return false;
    }
    for (int i = 0; i < Joints; ++i) {
      if (!(joint_min_rad(i) < joint_max_rad(i)) || !(joint_velocity_max_radps(i) > Scalar(0))) return false;
    }
    for (const auto& link : links) {
      if (link.body < 0 || link.body > Joints) return false;
      if (!all_finite(link.from_local_m) || !all_finite(link.to_local_m)) return false;
      if (!is_finite_non_negative(link.radius_m)) return false;
    }
    return true;
  }

  // True when every joint is inside [min, max].
  bool within_joint_limits(const Vector<Scalar, Joints>& theta) const {
    for (int i = 0; i < Joints; ++i) {
      if (!(theta(i) >= joint_min_rad(i) && theta(i) <= joint_max_rad(i))) return false;
    }
    return true;
  }

  // Converts the whole model to another scalar type (e.g. a double description to float or fixed point).
  template <typename Other>
  RobotModel<Other, Joints, Links> cast() const {
    RobotModel<Other, Joints, Links> out;
    for (int i = 0; i < Joints; ++i) {
      const auto& j = dh[static_cast<std::size_t>(i)];
      out.dh[static_cast<std::size_t>(i)] = dh_joint(scalar_cast<Other>(j.a_m), scalar_cast<Other>(j.alpha_rad),
                                                     scalar_cast<Other>(j.d_m), scalar_cast<Other>(j.theta_offset_rad));
    }
    out.joint_min_rad = scalar_cast<Other>(joint_min_rad);
    out.joint_max_rad = scalar_cast<Other>(joint_max_rad);
    out.joint_velocity_max_radps = scalar_cast<Other>(joint_velocity_max_radps);
    for (int l = 0; l < Links; ++l) {
      const auto& link = links[static_cast<std::size_t>(l)];
      out.links[static_cast<std::size_t>(l)] = {link.body, scalar_cast<Other>(link.from_local_m),
                                                scalar_cast<Other>(link.to_local_m), scalar_cast<Other>(link.radius_m)};
    }
    return out;
  }
};

}  // namespace ntoa
