// SPDX-License-Identifier: Apache-2.0
// kdl_peer.hpp - the same DH chain built in Orocos KDL from the model's DH rows, the reference for FK and
// Jacobians in the tests and the peer of the benchmarks. Standard rows map to KDL's Frame::DH after a
// RotZ joint; modified (Craig) rows put each row's twist and length before its joint (a fixed first segment
// holds row 1's); base and tool become fixed first and last segments. The built-in robots are also checked against chains
// that kdl_parser reads from URDF files (urdf_peer.hpp), which share nothing with these rows.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa::test {

inline KDL::Frame twist_then_length(double alpha_rad, double a_m) {
  return KDL::Frame(KDL::Rotation::RotX(alpha_rad), KDL::Vector(a_m, 0, 0));
}

inline bool is_identity(const RigidTransform<double>& t) {
  return !t.rotates() && t.position_m == Vector3<double>::Zero();
}

inline KDL::Segment fixed_segment(const RigidTransform<double>& t) {
  const auto& r = t.rotation;
  const auto& p = t.position_m;
  return KDL::Segment(
      KDL::Joint(KDL::Joint::None),
      KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                 KDL::Vector(p.x(), p.y(), p.z())));
}

template <int Joints, int Links, unsigned Features>
KDL::Chain kdl_chain(const RobotModel<double, Joints, Links, Features>& narrow) {
  const RobotModel<double, Joints, Links> model = narrow;  // every model type widens to the full one
  KDL::Chain chain;
  if (!is_identity(model.base)) chain.addSegment(fixed_segment(model.base));
  const auto& dh = model.dh;
  if (model.convention == DhConvention::standard) {
    for (const auto& j : dh) {
      chain.addSegment(
          KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad)));
    }
  } else {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), twist_then_length(dh[0].alpha_rad, dh[0].a_m)));
    for (std::size_t i = 0; i < dh.size(); ++i) {
      KDL::Frame tip(KDL::Rotation::RotZ(dh[i].theta_offset_rad), KDL::Vector(0, 0, dh[i].d_m));
      if (i + 1 < dh.size()) tip = tip * twist_then_length(dh[i + 1].alpha_rad, dh[i + 1].a_m);
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), tip));
    }
  }
  if (!is_identity(model.tool)) chain.addSegment(fixed_segment(model.tool));
  return chain;
}

template <int Joints>
KDL::JntArray to_kdl(const Vector<double, Joints>& q) {
  KDL::JntArray out(Joints);
  for (int i = 0; i < Joints; ++i) out(static_cast<unsigned>(i)) = q(i);
  return out;
}

}  // namespace ntoa::test
