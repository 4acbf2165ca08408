// ntoa/kinematics/robot_spec.hpp - a robot as a data sheet (or the URDF importer, ntoa-robot) gives it, in
// double and constexpr: DH rows in either convention with joint offsets, asymmetric position limits,
// velocity and acceleration limits, the base and tool transforms and the link capsules. model_from_spec<Scalar>()
// builds the RobotModel (robot_model.hpp: the f(theta) of eq. 3) in any scalar type, so each robot header
// holds numbers only.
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

// A link between the origins of two consecutive frames lies in one body (standard convention: the later
// frame's, which holds the earlier origin at Rx(alpha)^T (-a, 0, -d); modified: the earlier frame's, which
// holds the later origin at Rx(alpha) (a, 0, d)); so does one from the last frame to the tool. Attached
// there, its points take one Jacobian instead of a blend of two.
template <typename Scalar, int Joints, int Links>
void attach_to_one_body(const RobotModel<Scalar, Joints, Links>& m, LinkSegment<Scalar>& link) {
  const bool origins = link.from_local_m == Vector3<Scalar>::Zero() && link.to_local_m == Vector3<Scalar>::Zero();
  const int lo = link.body < link.end_body() ? link.body : link.end_body();
  const int hi = link.body < link.end_body() ? link.end_body() : link.body;
  if (!link.spans_two_bodies() || !origins || hi != lo + 1 || lo < 0 || hi > Joints + 1) return;
  link.to_body = LinkSegment<Scalar>::kSameBody;
  if (hi == Joints + 1) {
    link.body = Joints;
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
}  // namespace detail

// Links between consecutive frame origins take their end points from the DH rows here: change a row
// afterwards and the link must follow (pa10_model's tool does so for its z_link).
template <typename Scalar, int Joints, int Links>
RobotModel<Scalar, Joints, Links> model_from_spec(const RobotSpec<Joints, Links>& spec) {
  RobotModel<Scalar, Joints, Links> m;
  m.convention = spec.convention;
  for (int i = 0; i < Joints; ++i) {
    const JointSpec& j = spec.joints[static_cast<std::size_t>(i)];
    m.dh[static_cast<std::size_t>(i)] = dh_joint(lit<Scalar>(j.a_m), lit<Scalar>(j.alpha_rad), lit<Scalar>(j.d_m),
                                                 lit<Scalar>(j.theta_offset_rad));
    m.joint_min_rad(i) = lit<Scalar>(j.min_rad);
    m.joint_max_rad(i) = lit<Scalar>(j.max_rad);
    m.joint_velocity_max_radps(i) = lit<Scalar>(j.max_velocity_radps);
    m.joint_acceleration_max_radps2(i) = lit<Scalar>(j.max_acceleration_radps2);
  }
  m.base = detail::transform_of<Scalar>(spec.base);
  m.tool = detail::transform_of<Scalar>(spec.tool);
  for (int l = 0; l < Links; ++l) {
    const LinkSpec& s = spec.links[static_cast<std::size_t>(l)];
    LinkSegment<Scalar>& link = m.links[static_cast<std::size_t>(l)];
    link = {s.from_body, s.to_body == s.from_body ? LinkSegment<Scalar>::kSameBody : s.to_body,
            detail::vector_of<Scalar>(s.from_local_m), detail::vector_of<Scalar>(s.to_local_m), lit<Scalar>(s.radius_m)};
    detail::attach_to_one_body(m, link);
  }
  return m;
}

// Degrees to radians for data-sheet tables (constexpr: the conversion happens at compile time).
constexpr double degrees(double deg) { return deg * detail::kPi / 180.0; }

}  // namespace ntoa
