// kdl_peer.hpp - the same DH chain built in Orocos KDL, the trusted reference for FK and Jacobians in the
// tests and the peer of the benchmarks.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa::test {

template <int Joints, int Links>
KDL::Chain kdl_chain(const RobotModel<double, Joints, Links>& model) {
  KDL::Chain chain;
  for (const auto& j : model.dh) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad)));
  }
  return chain;
}

template <int Joints>
KDL::JntArray to_kdl(const Vector<double, Joints>& q) {
  KDL::JntArray out(Joints);
  for (int i = 0; i < Joints; ++i) out(static_cast<unsigned>(i)) = q(i);
  return out;
}

}  // namespace ntoa::test
