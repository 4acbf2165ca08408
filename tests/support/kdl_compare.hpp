// SPDX-License-Identifier: Apache-2.0
// kdl_compare.hpp - ntoa's forward kinematics and geometric Jacobian of the tool frame against a KDL chain
// over random configurations inside the joint limits: worst position (m), orientation (rad, the angle of
// R_ntoa^T R_kdl) and Jacobian entry errors.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "kdl_peer.hpp"
#include "ntoa/kinematics/forward_kinematics.hpp"
#include "random_matrices.hpp"

namespace ntoa::test {

// The worse of two errors, NaN counting as the worst (std::max would drop it).
inline double worse(double worst, double error) { return std::isnan(error) ? HUGE_VAL : std::max(worst, error); }

struct ToolFrameErrors {
  double position_m = 0;
  double orientation_rad = 0;
  double jacobian = 0;
  bool solver_failed = false;
};

template <int Joints, int Links, unsigned Features>
ToolFrameErrors compare_tool_frame(const RobotModel<double, Joints, Links, Features>& model, const KDL::Chain& chain,
                                   std::uint64_t seed, int configurations) {
  ToolFrameErrors out;
  if (chain.getNrOfJoints() != static_cast<unsigned>(Joints)) {
    out.solver_failed = true;
    return out;
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  Random rng(seed);
  ChainPose<double, Joints> pose;
  Matrix<double, 6, Joints> j;
  KDL::Jacobian kj(Joints);
  for (int n = 0; n < configurations; ++n) {
    const Vector<double, Joints> q = rng.joints_within(model);
    forward_kinematics(model, q, pose);
    end_effector_geometric_jacobian(pose, j);
    const KDL::JntArray kq = to_kdl(q);
    KDL::Frame f;
    if (fk.JntToCart(kq, f) < 0 || jac_solver.JntToJac(kq, kj) < 0) out.solver_failed = true;
    Matrix3<double> r;
    for (int a = 0; a < 3; ++a) {
      out.position_m = worse(out.position_m, std::abs(pose.end_effector_m()(a) - f.p(a)));
      for (int b = 0; b < 3; ++b) r(a, b) = f.M(a, b);
    }
    out.orientation_rad =
        worse(out.orientation_rad, Eigen::AngleAxisd(pose.end_effector_rotation().transpose() * r).angle());
    for (int a = 0; a < 6; ++a) {
      for (int c = 0; c < Joints; ++c) {
        out.jacobian = worse(out.jacobian, std::abs(j(a, c) - kj(static_cast<unsigned>(a), static_cast<unsigned>(c))));
      }
    }
  }
  return out;
}

}  // namespace ntoa::test
