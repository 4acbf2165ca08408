// The README's usage example, built against the installed package: one NTOA step on the PA10.
#include <cstdio>

#include "ntoa/ntoa.hpp"

int main() {
  ntoa::NtoaController<double, 7, 4, 1> controller;
  ntoa::ObstacleSet<double, 1> obstacles;
  obstacles.add(ntoa::Obstacle<double>::point({-0.29, -0.06, 0.72}));
  const auto params = ntoa::SchemeParams<double>::ntoa(10.0, 10.0, 1.0, {0.20, 0.05, 2.0});
  if (controller.configure(ntoa::pa10_model<double>(), params, obstacles) != ntoa::ConfigStatus::ok) return 1;

  ntoa::StepInput<double, 7> in;
  in.theta_rad << 0, -0.785398, 0, 1.570796, 0, -0.785398, 0;
  in.desired_position_m << -0.3, -0.05, 1.0;
  in.desired_velocity_mps.setZero();
  const auto result = controller.step(in, 1e-3);
  std::printf("status %s, |qd| = %.4f rad/s, d_m = %.3f m\n", ntoa::to_string(result.status), result.qd_radps.norm(),
              result.min_distance_m);
  return result.status == ntoa::StepStatus::ok && ntoa::all_finite(result.qd_radps) ? 0 : 1;
}
