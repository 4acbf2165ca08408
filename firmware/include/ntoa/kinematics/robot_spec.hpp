// SPDX-License-Identifier: Apache-2.0
// ntoa/kinematics/robot_spec.hpp - a robot as a data sheet (or the URDF importer, ntoa-robot) gives it, in
// double and constexpr: DH rows in either convention with joint offsets, asymmetric position limits,
// velocity and acceleration limits, the base and tool transforms and the link capsules. model_of<Scalar, kSpec>()
// builds a constexpr spec's RobotModel (robot_model.hpp: the f(theta) of eq. 3) in any scalar type, in the
// type with only the features the spec uses (features_of); model_from_spec<Scalar>(spec) a run-time spec's in
// the full type. Each robot header holds numbers only.
#pragma once

#include <array>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa {

struct JointSpec {
  double a_m;
  double alpha_rad;
  double d_m;
  double theta_offset_rad;
  double min_rad;
  double max_rad;
  double max_velocity_radps;
  double max_acceleration_radps2;
};

// A rigid transform: the columns of `rotation` are the frame's axes in its parent (the world for the base,
// the last joint's frame for the tool), `position_m` its origin there.
struct TransformSpec {
  double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double position_m[3] = {0, 0, 0};
};

// A capsule between a point fixed in body `from_body` and a point fixed in body `to_body` (0 = base,
// k = after joint k, Joints + 1 = the tool).
struct LinkSpec {
  int from_body;
  double from_local_m[3];
  int to_body;
  double to_local_m[3];
  double radius_m;
};

// The segment between the origins of frames `from_frame` and `to_frame`.
constexpr LinkSpec frame_link(int from_frame, int to_frame, double radius_m = 0) {
  return {from_frame, {0, 0, 0}, to_frame, {0, 0, 0}, radius_m};
}
// A segment along the z axis of `body`, from its origin to `length_m` (the shape of arms with a = 0).
constexpr LinkSpec z_link(int body, double length_m, double radius_m = 0) {
  return {body, {0, 0, 0}, body, {0, 0, length_m}, radius_m};
}

template <int Joints, int Links>
struct RobotSpec {
  static constexpr int kJoints = Joints;
  static constexpr int kLinks = Links;
  DhConvention convention = DhConvention::standard;
  std::array<JointSpec, Joints> joints;
  TransformSpec tool;
  std::array<LinkSpec, Links> links;
  TransformSpec base{};  // the DH base frame in the world (identity: the world is the base)
};

namespace detail {
inline constexpr double kPi = 3.14159265358979323846;

template <typename Scalar>
Vector3<Scalar> vector_of(const double (&v)[3]) {
  return Vector3<Scalar>(lit<Scalar>(v[0]), lit<Scalar>(v[1]), lit<Scalar>(v[2]));
}

template <typename Scalar>
RigidTransform<Scalar> transform_of(const TransformSpec& t) {
  RigidTransform<Scalar> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.rotation(r, c) = lit<Scalar>(t.rotation[r][c]);
  }
  out.position_m = vector_of<Scalar>(t.position_m);
  return out;
}

constexpr bool is_identity_rotation(const double (&r)[3][3]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (r[i][j] != (i == j ? 1.0 : 0.0)) return false;
    }
  }
  return true;
}
constexpr bool is_zero(const double (&v)[3]) { return v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0; }

// A link between the origins of two consecutive frames lies in one body (standard convention: the later
// frame's, which holds the earlier origin at Rx(alpha)^T (-a, 0, -d); modified: the earlier frame's, which
// holds the later origin at Rx(alpha) (a, 0, d)); so does one from the last frame to the tool. Attached
// there, its points take one Jacobian instead of a blend of two.
constexpr bool joins_consecutive_origins(const LinkSpec& s, int joints) {
  const int lo = s.from_body < s.to_body ? s.from_body : s.to_body;
  const int hi = s.from_body < s.to_body ? s.to_body : s.from_body;
  return is_zero(s.from_local_m) && is_zero(s.to_local_m) && hi == lo + 1 && lo >= 0 && hi <= joints + 1;
}

template <typename Model>
void attach_to_one_body(const Model& m, LinkSegment<typename Model::scalar_type>& link) {
  using Scalar = typename Model::scalar_type;
  const int hi = link.body < link.end_body() ? link.end_body() : link.body;
  const int lo = hi - 1;
  link.to_body = LinkSegment<Scalar>::kSameBody;
  if (hi == Model::kJoints + 1) {
    link.body = Model::kJoints;
    link.to_local_m = m.tool.position_m;
    return;
  }
  const DhJoint<Scalar>& j = m.dh[static_cast<std::size_t>(hi - 1)];
  if (m.convention == DhConvention::standard) {
    link.body = hi;
    link.from_local_m = Vector3<Scalar>(-j.a_m, -(j.sin_alpha * j.d_m), -(j.cos_alpha * j.d_m));
  } else {
    link.body = lo;
    link.to_local_m = Vector3<Scalar>(j.a_m, -(j.sin_alpha * j.d_m), j.cos_alpha * j.d_m);
  }
}

// The model of a spec, in any model type that holds what the spec uses (model_of checks that at compile
// time; model_from_spec's full type holds everything).
template <typename Model, int Joints, int Links>
void fill_from_spec(const RobotSpec<Joints, Links>& spec, Model& m) {
  using Scalar = typename Model::scalar_type;
  m.convention = spec.convention;
  for (int i = 0; i < Joints; ++i) {
    const JointSpec& j = spec.joints[static_cast<std::size_t>(i)];
    m.dh[static_cast<std::size_t>(i)] =
        dh_joint(lit<Scalar>(j.a_m), lit<Scalar>(j.alpha_rad), lit<Scalar>(j.d_m), lit<Scalar>(j.theta_offset_rad));
    m.joint_min_rad(i) = lit<Scalar>(j.min_rad);
    m.joint_max_rad(i) = lit<Scalar>(j.max_rad);
    m.joint_velocity_max_radps(i) = lit<Scalar>(j.max_velocity_radps);
    m.joint_acceleration_max_radps2(i) = lit<Scalar>(j.max_acceleration_radps2);
  }
  if constexpr (Model::has(robot_feature::kBaseTransform)) m.base = transform_of<Scalar>(spec.base);
  if constexpr (Model::has(robot_feature::kToolRotation)) {
    m.tool = transform_of<Scalar>(spec.tool);
  } else {
    m.tool.position_m = vector_of<Scalar>(spec.tool.position_m);
  }
  for (int l = 0; l < Links; ++l) {
    const LinkSpec& s = spec.links[static_cast<std::size_t>(l)];
    LinkSegment<Scalar>& link = m.links[static_cast<std::size_t>(l)];
    link = {s.from_body, s.to_body == s.from_body ? LinkSegment<Scalar>::kSameBody : s.to_body,
            vector_of<Scalar>(s.from_local_m), vector_of<Scalar>(s.to_local_m), lit<Scalar>(s.radius_m)};
    if (s.to_body != s.from_body && joins_consecutive_origins(s, Joints)) attach_to_one_body(m, link);
  }
}
}  // namespace detail

// The features (robot_model.hpp) a model type needs to hold a spec.
template <int Joints, int Links>
constexpr unsigned features_of(const RobotSpec<Joints, Links>& spec) {
  using namespace robot_feature;
  unsigned f = spec.convention == DhConvention::modified ? kModifiedDh : kStandardDh;
  if (!detail::is_identity_rotation(spec.base.rotation) || !detail::is_zero(spec.base.position_m)) f |= kBaseTransform;
  if (!detail::is_identity_rotation(spec.tool.rotation)) f |= kToolRotation;
  for (const LinkSpec& s : spec.links) {
    if (s.to_body != s.from_body && !detail::joins_consecutive_origins(s, Joints)) f |= kTwoBodyLinks;
  }
  return f;
}

// The model type of a spec known at compile time: only the features it uses.
template <typename Scalar, const auto& Spec>
using ModelOf =
    RobotModel<Scalar, std::decay_t<decltype(Spec)>::kJoints, std::decay_t<decltype(Spec)>::kLinks, features_of(Spec)>;

// The model of a spec known at compile time (a built-in arm, an imported header), of type ModelOf.
// Links between consecutive frame origins take their end points from the DH rows here: change a row
// afterwards and the link must follow (pa10_model's tool does so for its z_link).
template <typename Scalar, const auto& Spec>
ModelOf<Scalar, Spec> model_of() {
  ModelOf<Scalar, Spec> m;
  detail::fill_from_spec(Spec, m);
  return m;
}

// The model of a spec known at run time, in the type that holds every feature.
template <typename Scalar, int Joints, int Links>
RobotModel<Scalar, Joints, Links> model_from_spec(const RobotSpec<Joints, Links>& spec) {
  RobotModel<Scalar, Joints, Links> m;
  detail::fill_from_spec(spec, m);
  return m;
}

// Degrees to radians for data-sheet tables (constexpr: the conversion happens at compile time).
constexpr double degrees(double deg) { return deg * detail::kPi / 180.0; }

}  // namespace ntoa
