// SPDX-License-Identifier: Apache-2.0
// ntoa/kinematics/forward_kinematics.hpp - forward kinematics of every frame of a DH chain (standard or
// modified convention) and of its tool, the end-effector position f(theta) of eq. (3), and Jacobians: the
// position Jacobian J of eq. (4)-(6), the geometric (position and orientation) Jacobian of a pose task and
// the critical-point Jacobians J_Ci of the escape velocity (columns of joints after the point's body are zero).
#pragma once

#include <array>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa {

namespace detail {
// a u + b v: one function for the four column mixes (one copy in flash, not one per expression).
template <typename Scalar>
Vector3<Scalar> combine(Scalar a, const Vector3<Scalar>& u, Scalar b, const Vector3<Scalar>& v) {
  return Vector3<Scalar>(a * u.x() + b * v.x(), a * u.y() + b * v.y(), a * u.z() + b * v.z());
}

// s v, with the exact coefficients 0 and +-1 taken without products: the twists 0 and +-pi/2 of common DH
// tables (whose cosines and sines are exact in fixed point), zero offsets, link points on a frame's axis.
template <typename Scalar>
Vector3<Scalar> scaled(Scalar s, const Vector3<Scalar>& v) {
  if (s == Scalar(0)) return Vector3<Scalar>::Zero();
  if (s == Scalar(1)) return v;
  if (s == Scalar(-1)) return -v;
  return s * v;
}
}  // namespace detail

// Pose of all frames in the world: frame 0 is the DH base (the model's base transform), frame k follows
// joint k, frame Joints + 1 is the tool (the last joint's frame when the model has no tool). Joint i
// (0-based) turns about joint_axis(i) through joint_origin_m(i): z and origin of frame i in the standard
// convention, of frame i + 1 in the modified one. `Features` (robot_feature) says which model types the pose
// can hold: without kToolRotation the tool frame keeps the last frame's axes and stores no rotation of its
// own; with one convention the joint axes' frames are known at compile time. The default holds any model.
template <typename Scalar, int Joints, unsigned Features = robot_feature::kAll>
struct ChainPose {
  static constexpr unsigned kFeatures = Features;
  static constexpr int kToolFrame = Joints + 1;
  static constexpr bool kToolRotates = robot_feature::has(Features, robot_feature::kToolRotation);
  std::array<Matrix3<Scalar>, Joints + (kToolRotates ? 2 : 1)> rotation;
  std::array<Vector3<Scalar>, Joints + 2> origin_m;
  int axis_frame_offset = 0;  // 0: standard, 1: modified (read only when the pose holds both conventions)

  const Matrix3<Scalar>& frame_rotation(int frame) const { return rotation[rotation_index(frame)]; }
  const Vector3<Scalar>& frame_origin_m(int frame) const { return origin_m[static_cast<std::size_t>(frame)]; }
  const Vector3<Scalar>& end_effector_m() const { return origin_m[kToolFrame]; }
  const Matrix3<Scalar>& end_effector_rotation() const { return frame_rotation(kToolFrame); }
  Vector3<Scalar> joint_axis(int joint) const { return rotation[axis_frame(joint)].col(2); }
  const Vector3<Scalar>& joint_origin_m(int joint) const { return origin_m[axis_frame(joint)]; }
  std::size_t axis_frame(int joint) const {
    const auto k = static_cast<std::size_t>(joint);
    if constexpr (!robot_feature::has(Features, robot_feature::kModifiedDh)) {
      return k;
    } else if constexpr (!robot_feature::has(Features, robot_feature::kStandardDh)) {
      return k + 1;
    } else {
      return k + static_cast<std::size_t>(axis_frame_offset);
    }
  }
  static std::size_t rotation_index(int frame) {
    return static_cast<std::size_t>(!kToolRotates && frame == kToolFrame ? Joints : frame);
  }
  Vector3<Scalar> to_world(int body, const Vector3<Scalar>& local_m) const {
    // Link points usually lie on a frame axis: terms with a zero coordinate are not formed.
    Vector3<Scalar> p = frame_origin_m(body);
    const Matrix3<Scalar>& r = frame_rotation(body);
    for (int axis = 0; axis < 3; ++axis) {
      if (local_m(axis) != Scalar(0)) p += detail::scaled(local_m(axis), Vector3<Scalar>(r.col(axis)));
    }
    return p;
  }
  // R_body v, with the terms of zero components of v skipped.
  Vector3<Scalar> rotated(int body, const Vector3<Scalar>& v) const {
    const Matrix3<Scalar>& r = frame_rotation(body);
    Vector3<Scalar> out = Vector3<Scalar>::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      if (v(axis) != Scalar(0)) out += detail::scaled(v(axis), Vector3<Scalar>(r.col(axis)));
    }
    return out;
  }
};

namespace detail {
// Standard convention: frame k+1 = frame k * Rz(q) * Tz(d) * Tx(a) * Rx(alpha), applied column by column:
// R Rz(q) mixes the first two columns (12 products), Rx(alpha) the last two (12 more; none for alpha = 0 or
// +-pi/2 in fixed point, whose cosine and sine are exactly 0 and +-1 there), and the origin moves by d along
// the old z axis and a along the new x axis (3 + 3, none when zero: a = 0 on the PA10). At most 30 products
// per joint where the 3x3 and 3x1 matrix products of the full DH matrix take 42; 12 to 15 on the PA10 in
// fixed point.
template <typename Scalar>
void standard_dh_frame(const DhJoint<Scalar>& dh, Scalar sq, Scalar cq, const Matrix3<Scalar>& r,
                       const Vector3<Scalar>& o, Matrix3<Scalar>& next, Vector3<Scalar>& next_o) {
  const Vector3<Scalar> x = r.col(0), y_old = r.col(1), z = r.col(2);
  const Vector3<Scalar> y = combine(cq, y_old, -sq, x);
  next.col(0) = combine(cq, x, sq, y_old);
  next.col(1) = scaled(dh.cos_alpha, y) + scaled(dh.sin_alpha, z);
  next.col(2) = scaled(dh.cos_alpha, z) - scaled(dh.sin_alpha, y);
  next_o = o + scaled(dh.d_m, z) + scaled(dh.a_m, Vector3<Scalar>(next.col(0)));
}

// Modified convention: frame k+1 = frame k * Rx(alpha) * Tx(a) * Rz(q) * Tz(d), in the same column form:
// the twist mixes y and z first, the origin moves by a along x, the joint mixes x and y, then d along z.
template <typename Scalar>
void modified_dh_frame(const DhJoint<Scalar>& dh, Scalar sq, Scalar cq, const Matrix3<Scalar>& r,
                       const Vector3<Scalar>& o, Matrix3<Scalar>& next, Vector3<Scalar>& next_o) {
  const Vector3<Scalar> x = r.col(0), y_old = r.col(1), z_old = r.col(2);
  const Vector3<Scalar> y = scaled(dh.cos_alpha, y_old) + scaled(dh.sin_alpha, z_old);
  const Vector3<Scalar> z = scaled(dh.cos_alpha, z_old) - scaled(dh.sin_alpha, y_old);
  next.col(0) = combine(cq, x, sq, y);
  next.col(1) = combine(cq, y, -sq, x);
  next.col(2) = z;
  next_o = o + scaled(dh.a_m, x) + scaled(dh.d_m, z);
}
}  // namespace detail

// All frames of the chain at theta from the base transform, then the tool frame (the last frame's axes
// when there is no tool rotation). The pose must hold the model's convention and tool.
template <typename Scalar, int Joints, int Links, unsigned Features, unsigned PoseFeatures>
void forward_kinematics(const RobotModel<Scalar, Joints, Links, Features>& model,
                        const Vector<Scalar, Joints>& theta_rad, ChainPose<Scalar, Joints, PoseFeatures>& pose) {
  using namespace robot_feature;
  static_assert(includes(PoseFeatures, Features & (kStandardDh | kModifiedDh | kToolRotation)),
                "the pose type cannot hold this model's convention or tool");
  constexpr bool kEitherConvention = has(Features, kStandardDh | kModifiedDh);
  const bool modified = kEitherConvention ? model.convention == DhConvention::modified : has(Features, kModifiedDh);
  pose.axis_frame_offset = modified ? 1 : 0;
  if constexpr (has(Features, kBaseTransform)) {
    pose.rotation[0] = model.base.rotation;
    pose.origin_m[0] = model.base.position_m;
  } else {
    pose.rotation[0].setIdentity();
    pose.origin_m[0].setZero();
  }
  for (int i = 0; i < Joints; ++i) {
    const auto& dh = model.dh[static_cast<std::size_t>(i)];
    const Scalar q = theta_rad(i) + dh.theta_offset_rad;
    Scalar sq(0), cq(0);
    math::sin_cos(q, sq, cq);
    const auto k = static_cast<std::size_t>(i);
    if (modified) {
      if constexpr (has(Features, kModifiedDh)) {
        detail::modified_dh_frame(dh, sq, cq, pose.rotation[k], pose.origin_m[k], pose.rotation[k + 1],
                                  pose.origin_m[k + 1]);
      }
    } else if constexpr (has(Features, kStandardDh)) {
      detail::standard_dh_frame(dh, sq, cq, pose.rotation[k], pose.origin_m[k], pose.rotation[k + 1],
                                pose.origin_m[k + 1]);
    }
  }
  constexpr auto last = static_cast<std::size_t>(Joints);
  pose.origin_m[last + 1] = pose.to_world(Joints, model.tool.position_m);
  if constexpr (ChainPose<Scalar, Joints, PoseFeatures>::kToolRotates) {
    if constexpr (has(Features, kToolRotation)) {
      if (model.tool.rotates()) {
        for (int c = 0; c < 3; ++c) {  // R_tool columns in the world: R_last times each, zero entries skipped
          pose.rotation[last + 1].col(c) = pose.rotated(Joints, Vector3<Scalar>(model.tool.rotation.col(c)));
        }
        return;
      }
    }
    pose.rotation[last + 1] = pose.rotation[last];
  }
}

// Column i of the position Jacobian of a world point p rigidly attached to `body`:
// z_{i-1} x (p - o_{i-1}) for joints 1..body, zero beyond. Written into `jac` (the step's form: no
// 3 x Joints temporary on its stack).
// The tool's position f(theta) of eq. (3) alone: where a path starts, or a check of where the tool went.
template <typename Scalar, int Joints, int Links, unsigned Features>
Vector3<Scalar> tool_position_m(const RobotModel<Scalar, Joints, Links, Features>& model,
                                const Vector<Scalar, Joints>& theta_rad) {
  ChainPose<Scalar, Joints, Features> pose;
  forward_kinematics(model, theta_rad, pose);
  return pose.end_effector_m();
}

template <typename Scalar, int Joints, unsigned F>
void point_jacobian(const ChainPose<Scalar, Joints, F>& pose, int body, const Vector3<Scalar>& p_m,
                    Matrix<Scalar, 3, Joints>& jac) {
  jac.setZero();
  for (int i = 0; i < body && i < Joints; ++i) {
    jac.col(i) = pose.joint_axis(i).cross(p_m - pose.joint_origin_m(i));
  }
}

template <typename Scalar, int Joints, unsigned F>
Matrix<Scalar, 3, Joints> point_jacobian(const ChainPose<Scalar, Joints, F>& pose, int body,
                                         const Vector3<Scalar>& p_m) {
  Matrix<Scalar, 3, Joints> jac;
  point_jacobian(pose, body, p_m, jac);
  return jac;
}

// out += J^T v for the same point without forming J: component i is z_i . ((p - o_i) x v), for the joints
// that move the point.
template <typename Scalar, int Joints, unsigned F>
void add_point_jacobian_transpose_times(const ChainPose<Scalar, Joints, F>& pose, int body, const Vector3<Scalar>& p_m,
                                        const Vector3<Scalar>& v, Vector<Scalar, Joints>& out) {
  for (int i = 0; i < body && i < Joints; ++i) {
    out(i) += pose.joint_axis(i).dot((p_m - pose.joint_origin_m(i)).cross(v));
  }
}

template <typename Scalar, int Joints, unsigned F>
Vector<Scalar, Joints> point_jacobian_transpose_times(const ChainPose<Scalar, Joints, F>& pose, int body,
                                                      const Vector3<Scalar>& p_m, const Vector3<Scalar>& v) {
  Vector<Scalar, Joints> out = Vector<Scalar, Joints>::Zero();
  add_point_jacobian_transpose_times(pose, body, p_m, v, out);
  return out;
}

// The end-effector position Jacobian J(theta) of eq. (4): the point Jacobian of the tool centre point.
template <typename Scalar, int Joints, unsigned F>
void end_effector_jacobian(const ChainPose<Scalar, Joints, F>& pose, Matrix<Scalar, 3, Joints>& jac) {
  point_jacobian(pose, Joints, pose.end_effector_m(), jac);
}

// The geometric Jacobian of the tool frame, [v; omega] = J qd: column i is [z_i x (p - o_i); z_i].
template <typename Scalar, int Joints, unsigned F>
void end_effector_geometric_jacobian(const ChainPose<Scalar, Joints, F>& pose, Matrix<Scalar, 6, Joints>& jac) {
  for (int i = 0; i < Joints; ++i) {
    const Vector3<Scalar> z = pose.joint_axis(i);
    jac.col(i).template head<3>() = z.cross(pose.end_effector_m() - pose.joint_origin_m(i));
    jac.col(i).template tail<3>() = z;
  }
}

template <typename Scalar, int Joints, unsigned F>
Matrix<Scalar, 3, Joints> end_effector_jacobian(const ChainPose<Scalar, Joints, F>& pose) {
  return point_jacobian(pose, Joints, pose.end_effector_m());
}

// The Jacobian of a task of `jac`'s rows: the tool's position (3) or its pose (6, the geometric Jacobian).
template <typename Scalar, int Joints, unsigned F>
void task_jacobian(const ChainPose<Scalar, Joints, F>& pose, Matrix<Scalar, 3, Joints>& jac) {
  end_effector_jacobian(pose, jac);
}
template <typename Scalar, int Joints, unsigned F>
void task_jacobian(const ChainPose<Scalar, Joints, F>& pose, Matrix<Scalar, 6, Joints>& jac) {
  end_effector_geometric_jacobian(pose, jac);
}

}  // namespace ntoa
