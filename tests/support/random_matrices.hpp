// SPDX-License-Identifier: Apache-2.0
// random_matrices.hpp - seeded generators of test matrices with a chosen singular spectrum, and random
// joint configurations inside a robot's limits.
#pragma once

#include <Eigen/QR>
#include <random>

#include "ntoa/kinematics/robot_model.hpp"

namespace ntoa::test {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }

  template <int R, int C>
  Eigen::Matrix<double, R, C> uniform_matrix() {
    Eigen::Matrix<double, R, C> m;
    for (int c = 0; c < C; ++c)
      for (int r = 0; r < R; ++r) m(r, c) = uniform(-1.0, 1.0);
    return m;
  }

  template <int D>
  Eigen::Matrix<double, D, D> orthogonal() {
    const Eigen::Matrix<double, D, D> q =
        Eigen::HouseholderQR<Eigen::Matrix<double, D, D>>(uniform_matrix<D, D>()).householderQ();
    return q;
  }

  // U diag(sigma) V^T with random orthogonal U, V: sigma[0] = 1 and the others as given.
  template <int M, int N>
  Eigen::Matrix<double, M, N> with_spectrum(const Eigen::Matrix<double, (M < N ? M : N), 1>& sigma) {
    Eigen::Matrix<double, M, N> s = Eigen::Matrix<double, M, N>::Zero();
    for (int k = 0; k < sigma.size(); ++k) s(k, k) = sigma(k);
    return orthogonal<M>() * s * orthogonal<N>().transpose();
  }

  template <int Joints, int Links, unsigned Features>
  Vector<double, Joints> joints_within(const RobotModel<double, Joints, Links, Features>& model) {
    Vector<double, Joints> q;
    for (int i = 0; i < Joints; ++i) q(i) = uniform(model.joint_min_rad(i), model.joint_max_rad(i));
    return q;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ntoa::test
