// ntoa/kinematics/forward_kinematics.hpp - forward kinematics of every frame of a DH chain, the
// end-effector position f(theta) of eq. (3), and point Jacobians: the J of eq. (4)-(6) and the
// critical-point Jacobians J_Ci of the escape velocity (columns of joints after the point's body are zero).
#pragma once

#include <array>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa {

// Pose of all frames: frame 0 is the base, frame k follows joint k. Axis z_k = rotation[k].col(2)
// is the axis of joint k+1.
template <typename Scalar, int Joints>
struct ChainPose {
  std::array<Matrix3<Scalar>, Joints + 1> rotation;
  std::array<Vector3<Scalar>, Joints + 1> origin_m;

  const Vector3<Scalar>& end_effector_m() const { return origin_m[Joints]; }
  Vector3<Scalar> joint_axis(int joint) const { return rotation[static_cast<std::size_t>(joint)].col(2); }
  Vector3<Scalar> to_world(int body, const Vector3<Scalar>& local_m) const {
    const auto b = static_cast<std::size_t>(body);
    return origin_m[b] + rotation[b] * local_m;
  }
};

template <typename Scalar, int Joints, int Links>
void forward_kinematics(const RobotModel<Scalar, Joints, Links>& model, const Vector<Scalar, Joints>& theta_rad,
                        ChainPose<Scalar, Joints>& pose) {
  pose.rotation[0].setIdentity();
  pose.origin_m[0].setZero();
  for (int i = 0; i < Joints; ++i) {
    const auto& dh = model.dh[static_cast<std::size_t>(i)];
    const Scalar q = theta_rad(i) + dh.theta_offset_rad;
    const Scalar cq = math::cos(q);
    const Scalar sq = math::sin(q);
    const Scalar ca = dh.cos_alpha;
    const Scalar sa = dh.sin_alpha;
    Matrix3<Scalar> local;
    local << cq, -sq * ca, sq * sa,  //
        sq, cq * ca, -cq * sa,       //
        Scalar(0), sa, ca;
    const Vector3<Scalar> offset(dh.a_m * cq, dh.a_m * sq, dh.d_m);
    const auto prev = static_cast<std::size_t>(i);
    pose.origin_m[prev + 1] = pose.origin_m[prev] + pose.rotation[prev] * offset;
    pose.rotation[prev + 1] = pose.rotation[prev] * local;
  }
}

// Column i of the position Jacobian of a world point p rigidly attached to `body`:
// z_{i-1} x (p - o_{i-1}) for joints 1..body, zero beyond. Written into `jac` (the step's form: no
// 3 x Joints temporary on its stack).
template <typename Scalar, int Joints>
void point_jacobian(const ChainPose<Scalar, Joints>& pose, int body, const Vector3<Scalar>& p_m, Matrix<Scalar, 3, Joints>& jac) {
  jac.setZero();
  for (int i = 0; i < body && i < Joints; ++i) {
    jac.col(i) = pose.joint_axis(i).cross(p_m - pose.origin_m[static_cast<std::size_t>(i)]);
  }
}

template <typename Scalar, int Joints>
Matrix<Scalar, 3, Joints> point_jacobian(const ChainPose<Scalar, Joints>& pose, int body, const Vector3<Scalar>& p_m) {
  Matrix<Scalar, 3, Joints> jac;
  point_jacobian(pose, body, p_m, jac);
  return jac;
}

// J^T v for the same point without forming J: component i is z_{i-1} . ((p - o_{i-1}) x v).
template <typename Scalar, int Joints>
Vector<Scalar, Joints> point_jacobian_transpose_times(const ChainPose<Scalar, Joints>& pose, int body,
                                                      const Vector3<Scalar>& p_m, const Vector3<Scalar>& v) {
  Vector<Scalar, Joints> out = Vector<Scalar, Joints>::Zero();
  for (int i = 0; i < body && i < Joints; ++i) {
    out(i) = pose.joint_axis(i).dot((p_m - pose.origin_m[static_cast<std::size_t>(i)]).cross(v));
  }
  return out;
}

// The end-effector position Jacobian J(theta) of eq. (4): the point Jacobian of the last frame's origin.
template <typename Scalar, int Joints>
void end_effector_jacobian(const ChainPose<Scalar, Joints>& pose, Matrix<Scalar, 3, Joints>& jac) {
  point_jacobian(pose, Joints, pose.end_effector_m(), jac);
}

template <typename Scalar, int Joints>
Matrix<Scalar, 3, Joints> end_effector_jacobian(const ChainPose<Scalar, Joints>& pose) {
  return point_jacobian(pose, Joints, pose.end_effector_m());
}

}  // namespace ntoa
