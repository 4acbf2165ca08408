// SPDX-License-Identifier: Apache-2.0
// The pose task on target: the Franka Panda's NTOA step (m = 6, the paper's scheme: escape in the one
// null-space dimension the pose task leaves) in the core's scalar type, for the budget rows of the Panda
// pose task. The scene is the extended panda_pose_point (docs/reproduction.md), typed in here (the target
// reads no JSON) and without its joint-limit term (the paper's scheme): the ready pose, a circle of radius
// 0.1 m through the initial tool tip, the tool's orientation held, a point beside the forearm.
// 3 s at 1 kHz with the plant integrated in double; prints d_m, MAV e, MAV e_o, worst sweeps and the
// SysTick ticks of every step in the self-test's format, then POSE STEP PASS or FAIL.
#include <cstdint>

#include "ntoa/control/ntoa_controller.hpp"
#include "ntoa/hal/semihosting.hpp"
#include "ntoa/hal/systick_clock.hpp"
#include "ntoa/kinematics/orientation_error.hpp"
#include "ntoa/robots/panda.hpp"
#include "ntoa/scalar/fixed_eigen.hpp"
#include "ntoa/task/circle_path.hpp"
#include "scene_result.hpp"

namespace {

using Scalar = NTOA_SCALAR;
using Controller =
    ntoa::NtoaController<ntoa::PandaModel<Scalar>, 1, ntoa::kPoseTask, ntoa::controller_feature::kPaperScheme>;
constexpr double kPi = 3.14159265358979323846;
constexpr long kSteps = 3000;
constexpr double kMaxOrientationError_rad = 1e-4;

void print(const char* s) { ntoa::hal::semihosting_write(s); }
void print_int(long long v) { ntoa::hal::semihosting_write_int(v); }

struct Run : ntoa::selftest::SceneResult {
  double mav_rad = 0;  // max |e_o| over the axes
};

ntoa::StepInput<Scalar, 7, ntoa::kPoseTask> input_at(const ntoa::CirclePath& path, double t,
                                                     const ntoa::Vector<double, 7>& theta,
                                                     const ntoa::UnitQuaternion<Scalar>& q_d) {
  ntoa::StepInput<Scalar, 7, ntoa::kPoseTask> in{ntoa::scalar_cast<Scalar>(theta),
                                                 ntoa::scalar_cast<Scalar>(path.position_m(t)),
                                                 ntoa::scalar_cast<Scalar>(path.velocity_mps(t))};
  in.orientation.desired = q_d;
  return in;
}

// The step alone, out of line: the root of its stack measurement (budget.py).
__attribute__((noinline)) void pose_step(Controller& c, const Controller::Input& in, Scalar h, Controller::Result& r) {
  c.step(in, h, r);
}

void record(const ntoa::StepResult<Scalar, 7, ntoa::kPoseTask>& s, std::uint64_t ticks, Run& r) {
  for (int i = 0; i < 3; ++i) {
    const double o = ntoa::to_double(ntoa::math::abs(s.orientation_error_rad(i)));
    r.mav_rad = o > r.mav_rad ? o : r.mav_rad;
  }
  r.add_step(s, ticks);
}

Run run(ntoa::hal::SysTickClock& clock) {
  static Controller c;  // static storage: the workspace stays off the stack
  Run r;
  ntoa::ObstacleSet<Scalar, 1> obstacles;
  obstacles.add(
      ntoa::Obstacle<Scalar>::point({ntoa::lit<Scalar>(-0.002), ntoa::lit<Scalar>(0.074), ntoa::lit<Scalar>(0.67)}));
  const auto params =
      ntoa::SchemeParams<Scalar>::ntoa(ntoa::lit<Scalar>(10), ntoa::lit<Scalar>(10), ntoa::lit<Scalar>(1),
                                       {ntoa::lit<Scalar>(0.2), ntoa::lit<Scalar>(0.05), ntoa::lit<Scalar>(2)});
  if (c.configure(ntoa::panda_model<Scalar>(), params, obstacles) != ntoa::ConfigStatus::ok) {
    r.invalid = true;
    return r;
  }
  ntoa::Vector<double, 7> theta;
  theta << 0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4;
  ntoa::ChainPose<double, 7> pose;
  ntoa::forward_kinematics(ntoa::panda_model<double>(), theta, pose);
  ntoa::CirclePath path;
  path.radius_m = 0.1;
  path.start_m = pose.end_effector_m();
  const auto q_d = ntoa::quaternion_cast<Scalar>(ntoa::quaternion_of(pose.end_effector_rotation()));
  const double h = 1.0 / ntoa::selftest::kRateHz;
  const Scalar step_s = ntoa::ScalarTraits<Scalar>::from_double(h);
  Controller::Result s;
  for (long k = 0; k < kSteps; ++k) {
    const auto in = input_at(path, static_cast<double>(k) * h, theta, q_d);  // the harness's part, not timed
    const std::uint64_t t0 = clock.ticks();
    pose_step(c, in, step_s, s);
    record(s, clock.ticks() - t0, r);
    theta += h * ntoa::scalar_cast<double>(s.qd_radps);
  }
  return r;
}

}  // namespace

extern "C" int ntoa_app_main() {
  static ntoa::hal::SysTickClock clock(25000000u);
  const Run r = run(clock);
  const bool pass = r.passes() && r.mav_rad < kMaxOrientationError_rad;
  ntoa::selftest::print_scene_line("panda_pose", r, pass, print, print_int);
  print("orientation_error_nrad ");
  print_int(static_cast<long long>(r.mav_rad * 1e9));
  print(pass ? "\nPOSE STEP PASS\n" : "\nPOSE STEP FAIL\n");
  return pass ? 0 : 1;
}
