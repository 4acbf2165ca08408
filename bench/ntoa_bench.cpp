// SPDX-License-Identifier: Apache-2.0
// ntoa-bench: the firmware's SVD and full control step beside the peers in the same binary and run:
// Eigen's JacobiSVD (full U and V) and Orocos KDL's FK + Jacobian + pseudoinverse velocity solver.
// Inputs are PA10 Jacobians / joint states along the paper's circle, and Panda joint states along the
// pose task's circle (the extended scene panda_pose_point), cycled so caches see real variety.
// Ratios, not absolute times, are what docs/performance.md reports (bench/report.py).
#include <benchmark/benchmark.h>

#include <Eigen/SVD>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <vector>

#include "kdl_peer.hpp"
#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/ntoa.hpp"
#include "ntoa/sim/simulator.hpp"
#include "ntoa/task/paper_scenes.hpp"
#include "clearance_window.hpp"

namespace {

// Joint states of one NTOA run along the circle past the window (1 in every 10 of 10,000 steps).
const std::vector<ntoa::Vector<double, 7>>& trajectory() {
  static const std::vector<ntoa::Vector<double, 7>> states = [] {
    ntoa::NtoaController<ntoa::Pa10Model<double>, 1> c;
    ntoa::ObstacleSet<double, 1> obstacles;
    obstacles.add(ntoa::paper_window_obstacle());
    c.configure(ntoa::pa10_model<double>(),
                ntoa::SchemeParams<double>::ntoa(10, 10, ntoa::kPaperKappa, ntoa::paper_escape_profile()), obstacles);
    const ntoa::CirclePath path = ntoa::paper_circle();
    std::vector<ntoa::Vector<double, 7>> out;
    ntoa::Vector<double, 7> q = ntoa::paper_initial_joints();
    for (int k = 0; k < 10000; ++k) {
      const double t = k * 1e-3;
      if (k % 10 == 0) out.push_back(q);
      q += 1e-3 * c.step({q, path.position_m(t), path.velocity_mps(t), ntoa::Vector3<double>::Zero()}, 1e-3).qd_radps;
    }
    return out;
  }();
  return states;
}

// Position (3 x 7) or full geometric (6 x 7: linear over angular) Jacobians along the trajectory.
template <int M>
std::vector<Eigen::Matrix<double, M, 7>> jacobians() {
  const auto model = ntoa::pa10_model<double>();
  std::vector<Eigen::Matrix<double, M, 7>> out;
  for (const auto& q : trajectory()) {
    ntoa::ChainPose<double, 7> pose;
    ntoa::forward_kinematics(model, q, pose);
    Eigen::Matrix<double, M, 7> j;
    j.template topRows<3>() = ntoa::end_effector_jacobian(pose);
    if constexpr (M == 6) {
      for (int c = 0; c < 7; ++c) j.template block<3, 1>(3, c) = pose.joint_axis(c);
    }
    out.push_back(j);
  }
  return out;
}

template <typename Scalar, int M>
void svd_ntoa(benchmark::State& state) {
  std::vector<Eigen::Matrix<Scalar, M, 7>> inputs;
  for (const auto& j : jacobians<M>()) inputs.push_back(ntoa::scalar_cast<Scalar>(j));
  ntoa::JacobiSvd<Scalar, M, 7> svd;
  std::size_t i = 0;
  int worst_sweeps = 0;
  for (auto _ : state) {
    svd.compute(inputs[i]);
    benchmark::DoNotOptimize(svd.singular_values().data());
    worst_sweeps = std::max(worst_sweeps, svd.sweeps());
    i = (i + 1) % inputs.size();
  }
  state.counters["worst_sweeps"] = worst_sweeps;
}

template <int M>
void svd_eigen_jacobi(benchmark::State& state) {
  const auto inputs = jacobians<M>();
  Eigen::JacobiSVD<Eigen::Matrix<double, M, 7>> svd(M, 7, Eigen::ComputeFullU | Eigen::ComputeFullV);
  std::size_t i = 0;
  for (auto _ : state) {
    svd.compute(inputs[i], Eigen::ComputeFullU | Eigen::ComputeFullV);
    benchmark::DoNotOptimize(svd.singularValues().data());
    i = (i + 1) % inputs.size();
  }
}

// The worst relative |J X J - J| over the inputs: the accuracy each side buys with its time.
template <typename Pinv>
double worst_penrose_residual(const std::vector<Eigen::Matrix<double, 3, 7>>& inputs, Pinv pinv) {
  double worst = 0;
  for (const auto& j : inputs) worst = std::max(worst, (j * pinv(j) * j - j).norm() / j.norm());
  return worst;
}

void pinv_ntoa(benchmark::State& state) {
  const auto inputs = jacobians<3>();
  ntoa::JacobiSvd<double, 3, 7> svd;
  const auto pinv = [&svd](const Eigen::Matrix<double, 3, 7>& j) {
    svd.compute(j);
    return ntoa::pseudoinverse(svd);
  };
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pinv(inputs[i]).data());
    i = (i + 1) % inputs.size();
  }
  state.counters["penrose_jxj"] = worst_penrose_residual(inputs, pinv);
}

void pinv_eigen_jacobi(benchmark::State& state) {
  const auto inputs = jacobians<3>();
  Eigen::JacobiSVD<Eigen::Matrix<double, 3, 7>> svd(3, 7, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto pinv = [&svd](const Eigen::Matrix<double, 3, 7>& j) {
    svd.compute(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return Eigen::Matrix<double, 7, 3>(svd.solve(Eigen::Matrix3d::Identity()));
  };
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pinv(inputs[i]).data());
    i = (i + 1) % inputs.size();
  }
  state.counters["penrose_jxj"] = worst_penrose_residual(inputs, pinv);
}

// The timed loop: one controller step per iteration at 1 kHz, cycling through the inputs.
template <typename Controller, typename Input>
void time_steps(benchmark::State& state, Controller& c, const std::vector<Input>& inputs) {
  const auto h = ntoa::lit<typename Controller::scalar_type>(1e-3);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = c.step(inputs[i], h);
    benchmark::DoNotOptimize(r.qd_radps.data());
    i = (i + 1) % inputs.size();
  }
}

// One full control step (FK, Jacobian, SVD, critical points, escape, projection, saturation).
template <typename Scalar>
void step_ntoa(benchmark::State& state, const ntoa::Obstacle<double>& obstacle,
               ntoa::AvoidanceMode mode = ntoa::AvoidanceMode::escape) {
  // Every feature, so that the escape and the damper mode are timed in the same controller type.
  ntoa::NtoaController<ntoa::Pa10Model<Scalar>, 1, ntoa::kPositionTask, ntoa::controller_feature::kAll> c;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(obstacle.cast<Scalar>());
  auto params = ntoa::SchemeParams<double>::ntoa(10, 10, ntoa::kPaperKappa, ntoa::paper_escape_profile());
  params.avoidance = mode;
  if (c.configure(ntoa::pa10_model<Scalar>(), params.cast<Scalar>(), obstacles) != ntoa::ConfigStatus::ok) {
    state.SkipWithError("configure failed");
    return;
  }
  const ntoa::CirclePath path = ntoa::paper_circle();
  std::vector<ntoa::StepInput<Scalar, 7>> inputs;
  for (std::size_t k = 0; k < trajectory().size(); ++k) {
    const double t = static_cast<double>(k) * 1e-2;
    inputs.push_back({ntoa::scalar_cast<Scalar>(trajectory()[k]), ntoa::scalar_cast<Scalar>(path.position_m(t)),
                      ntoa::scalar_cast<Scalar>(path.velocity_mps(t)), ntoa::Vector3<Scalar>::Zero()});
  }
  time_steps(state, c, inputs);
}

template <typename Scalar>
void step_point(benchmark::State& state) {
  step_ntoa<Scalar>(state, ntoa::paper_point_obstacle());
}
template <typename Scalar>
void step_window(benchmark::State& state) {
  step_ntoa<Scalar>(state, ntoa::paper_window_obstacle());
}
// The damper's window (z = 1.12 m), which the circle passes within the damper's influence distance: the
// escape and the damper mode side by side (4 window edges x 4 links).
using ntoa::test::clearance_window;
template <typename Scalar>
void step_clearance_window_escape(benchmark::State& state) {
  step_ntoa<Scalar>(state, clearance_window());
}
template <typename Scalar>
void step_clearance_window_damper(benchmark::State& state) {
  step_ntoa<Scalar>(state, clearance_window(), ntoa::AvoidanceMode::damper);
}

// KDL: FK (ChainFkSolverPos_recursive) + Jacobian (ChainJntToJacSolver) + J^+ twist (ChainIkSolverVel_pinv),
// no obstacle handling at all, on the given chain and joint states.
void kdl_fk_jac_pinv(benchmark::State& state, const KDL::Chain& chain,
                     const std::vector<ntoa::Vector<double, 7>>& trajectory, const KDL::Twist& twist) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainIkSolverVel_pinv ik(chain);
  std::vector<KDL::JntArray> states;
  for (const auto& q : trajectory) states.push_back(ntoa::test::to_kdl(q));
  KDL::Frame frame;
  KDL::Jacobian j(7);
  KDL::JntArray qdot(7);
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(states[i], frame);
    jac.JntToJac(states[i], j);
    ik.CartToJnt(states[i], twist, qdot);
    benchmark::DoNotOptimize(qdot.data.data());
    i = (i + 1) % states.size();
  }
}

// The PA10's 3-D task (a linear twist) on its circle past the window.
void peer_kdl(benchmark::State& state) {
  kdl_fk_jac_pinv(state, ntoa::test::kdl_chain(ntoa::pa10_model<double>()), trajectory(),
                  KDL::Twist(KDL::Vector(0.05, -0.02, 0.03), KDL::Vector::Zero()));
}

// The Panda's pose task past the point (the extended scene panda_pose_point, 1 kHz): its recorded joint
// states (one in every 10 of 10,000 steps), desired positions and the orientation it holds.
struct PoseTrajectory {
  ntoa::sim::Scenario scene;
  std::vector<ntoa::Vector<double, 7>> theta;
  std::vector<ntoa::Vector3<double>> desired_m, desired_mps;
  ntoa::UnitQuaternion<double> orientation;
};

const PoseTrajectory& pose_trajectory() {
  static const PoseTrajectory t = [] {
    PoseTrajectory out;
    ntoa::sim::extended_scenario("panda_pose_point", out.scene);
    ntoa::sim::RunOptions o;
    o.mode = ntoa::sim::Mode::discrete;
    o.record_interval_s = 1e-2;
    for (const auto& s : ntoa::sim::run_simulation(out.scene, o).samples) {
      out.theta.push_back(s.theta_rad);
      out.desired_m.push_back(s.desired_m);
      out.desired_mps.push_back(out.scene.path.velocity_mps(s.t_s));
    }
    out.orientation = ntoa::quaternion_of(ntoa::cell::initial_tool_rotation(out.scene));
    return out;
  }();
  return t;
}

// One full pose-task step on the Panda (FK, 6 x 7 Jacobian, orientation error, SVD, critical points,
// escape in the one-dimensional null space, saturation), the joint-limit term off.
template <typename Scalar>
void step_pose(benchmark::State& state) {
  const PoseTrajectory& t = pose_trajectory();
  ntoa::NtoaController<ntoa::PandaModel<Scalar>, 1, ntoa::kPoseTask> c;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(t.scene.obstacles.front().cast<Scalar>());
  const auto params = ntoa::SchemeParams<double>::ntoa(10, 10, t.scene.kappa, t.scene.escape);
  if (c.configure(ntoa::panda_model<Scalar>(), params.cast<Scalar>(), obstacles) != ntoa::ConfigStatus::ok) {
    state.SkipWithError("configure failed");
    return;
  }
  std::vector<ntoa::StepInput<Scalar, 7, ntoa::kPoseTask>> inputs;
  for (std::size_t k = 0; k < t.theta.size(); ++k) {
    ntoa::StepInput<Scalar, 7, ntoa::kPoseTask> in{ntoa::scalar_cast<Scalar>(t.theta[k]),
                                                   ntoa::scalar_cast<Scalar>(t.desired_m[k]),
                                                   ntoa::scalar_cast<Scalar>(t.desired_mps[k])};
    in.orientation.desired = ntoa::quaternion_cast<Scalar>(t.orientation);
    inputs.push_back(in);
  }
  time_steps(state, c, inputs);
}

// KDL for the 6-D task on the same Panda states (no orientation error, no obstacle).
void peer_kdl_pose(benchmark::State& state) {
  kdl_fk_jac_pinv(state, ntoa::test::kdl_chain(ntoa::panda_model<double>()), pose_trajectory().theta,
                  KDL::Twist(KDL::Vector(0.05, -0.02, 0.03), KDL::Vector(0.01, 0.02, -0.01)));
}

}  // namespace

BENCHMARK(svd_ntoa<double, 3>)->Name("svd/ntoa/3x7/double");
BENCHMARK(svd_ntoa<float, 3>)->Name("svd/ntoa/3x7/float");
BENCHMARK(svd_ntoa<ntoa::Q32, 3>)->Name("svd/ntoa/3x7/fixed");
BENCHMARK(svd_ntoa<double, 6>)->Name("svd/ntoa/6x7/double");
BENCHMARK(svd_eigen_jacobi<3>)->Name("svd/eigen_jacobi/3x7/double");
BENCHMARK(svd_eigen_jacobi<6>)->Name("svd/eigen_jacobi/6x7/double");
BENCHMARK(pinv_ntoa)->Name("pinv/ntoa/3x7/double");
BENCHMARK(pinv_eigen_jacobi)->Name("pinv/eigen_jacobi/3x7/double");
BENCHMARK(step_point<double>)->Name("step/ntoa/point/double");
BENCHMARK(step_window<double>)->Name("step/ntoa/window/double");
BENCHMARK(step_point<float>)->Name("step/ntoa/point/float");
BENCHMARK(step_window<float>)->Name("step/ntoa/window/float");
BENCHMARK(step_point<ntoa::Q32>)->Name("step/ntoa/point/fixed");
BENCHMARK(step_clearance_window_escape<double>)->Name("step/ntoa/clearance_window/escape/double");
BENCHMARK(step_clearance_window_damper<double>)->Name("step/ntoa/clearance_window/damper/double");
BENCHMARK(step_clearance_window_escape<ntoa::Q32>)->Name("step/ntoa/clearance_window/escape/fixed");
BENCHMARK(step_clearance_window_damper<ntoa::Q32>)->Name("step/ntoa/clearance_window/damper/fixed");
BENCHMARK(peer_kdl)->Name("peer/kdl_fk_jac_pinv");
BENCHMARK(step_pose<double>)->Name("step/ntoa/panda_pose/double");
BENCHMARK(step_pose<float>)->Name("step/ntoa/panda_pose/float");
BENCHMARK(step_pose<ntoa::Q32>)->Name("step/ntoa/panda_pose/fixed");
BENCHMARK(peer_kdl_pose)->Name("peer/kdl_panda_fk_jac_pinv_6d");

BENCHMARK_MAIN();
