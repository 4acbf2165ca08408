// SPDX-License-Identifier: Apache-2.0
// ntoa/control/discrete_gains.hpp - gains for the discrete-time NTOA loop that place the poles of the
// sampled error dynamics where the continuous design of eq. (2) puts them.
//
// With J J^+ = I and a zero-order hold of period h, the error obeys
//   e_{k+1} = (1 - h kP) e_k - h kI s_k,   s_{k+1} = s_k + h e_k
// whose characteristic polynomial is z^2 - (2 - h kP) z + (1 - h kP + h^2 kI). It is stable only while
// h kP < 2 (and h kP < 1 for a non-oscillating response). The continuous poles lambda_1,2 of
// l^2 + kP l + kI map to z_i = exp(lambda_i h); matching the polynomial gives
//   kP' = (2 - z1 - z2) / h,   kI' = (1 - z1)(1 - z2) / h^2.
// For h kP << 1 this returns kP, kI to first order; for kP = kI = 1e5 at 1 kHz it returns about 1001, 1000
// (a dead-beat fast pole). Computed once at configuration, in double.
#pragma once

#include <cmath>

namespace ntoa {

struct PidGains {
  double kp;
  double ki;
};

inline PidGains pole_matched_discrete_gains(double kp, double ki, double period_s) {
  const double disc = kp * kp - 4.0 * ki;
  double sum = 0.0;      // z1 + z2
  double product = 0.0;  // z1 z2
  if (disc >= 0.0) {
    const double root = std::sqrt(disc);
    const double z1 = std::exp(0.5 * (-kp + root) * period_s);
    const double z2 = std::exp(0.5 * (-kp - root) * period_s);
    sum = z1 + z2;
    product = z1 * z2;
  } else {
    const double radius = std::exp(-0.5 * kp * period_s);  // |z| for lambda = -kP/2 +- i w
    sum = 2.0 * radius * std::cos(0.5 * std::sqrt(-disc) * period_s);
    product = radius * radius;
  }
  return {(2.0 - sum) / period_s, (1.0 - sum + product) / (period_s * period_s)};
}

// The gains a loop sampled at period h runs: kP and kI as given while h kP < 1; beyond, where forward Euler
// oscillates (and diverges past 2), their pole-matched equivalent. Returns whether they were replaced.
inline bool map_gains_to_sampled_loop(double& kp, double& ki, double period_s) {
  if (kp * period_s < 1.0) return false;
  const PidGains g = pole_matched_discrete_gains(kp, ki, period_s);
  kp = g.kp;
  ki = g.ki;
  return true;
}

// Forward-Euler stability of the sampled error loop (both roots inside the unit circle).
inline bool discrete_loop_is_stable(double kp, double ki, double period_s) {
  const double a1 = -(2.0 - period_s * kp);
  const double a0 = 1.0 - period_s * kp + period_s * period_s * ki;
  // Jury conditions for z^2 + a1 z + a0.
  return std::fabs(a0) < 1.0 && 1.0 + a1 + a0 > 0.0 && 1.0 - a1 + a0 > 0.0;
}

}  // namespace ntoa
