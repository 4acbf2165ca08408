// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/dormand_prince.hpp - adaptive embedded Runge-Kutta 5(4) of Dormand & Prince (1980) for the
// continuous-time closed loop. Error control on the 4th/5th-order difference with the mixed tolerance
// atol + rtol |x|, step-size control with safety 0.9 and factor limits [0.2, 5].
#pragma once

#include <algorithm>
#include <cmath>

#include "ntoa/scalar/types.hpp"

namespace ntoa::sim {

struct IntegratorOptions {
  double rtol = 1e-10;
  double atol = 1e-12;
  double initial_step_s = 1e-6;
  double max_step_s = 1e-3;
  double min_step_s = 1e-12;
  long max_steps = 10000000;  // accepted + rejected steps; beyond it the run fails (a bounded run)
};

struct IntegratorStats {
  long accepted = 0;
  long rejected = 0;
  long evaluations = 0;
};

// Integrates x' = f(t, x) from t0 to t1. `f(t, x, dx)` returns false to abort (the run failed);
// `on_step(t, x)` is called after every accepted step and returns false to stop early.
// Returns false when f aborted, the step size fell below min_step_s or max_steps were taken.
template <int D, typename Rhs, typename OnStep>
bool integrate_dopri5(Rhs&& f, OnStep&& on_step, double t0, double t1, Vector<double, D>& x,
                      const IntegratorOptions& opt, IntegratorStats& stats) {
  using V = Vector<double, D>;
  // Butcher tableau of Dormand-Prince 5(4).
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // b - b*: the embedded 4th-order weights subtracted from the 5th-order ones.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                   e7 = -1.0 / 40;

  double t = t0;
  double h = std::min(opt.initial_step_s, opt.max_step_s);
  V k1, k2, k3, k4, k5, k6, k7;
  if (!f(t, x, k1)) return false;
  ++stats.evaluations;
  while (t < t1) {
    h = std::min(h, t1 - t);
    const bool ok = f(t + c2 * h, V(x + h * a21 * k1), k2) && f(t + c3 * h, V(x + h * (a31 * k1 + a32 * k2)), k3) &&
                    f(t + c4 * h, V(x + h * (a41 * k1 + a42 * k2 + a43 * k3)), k4) &&
                    f(t + c5 * h, V(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)), k5) &&
                    f(t + h, V(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)), k6);
    if (!ok) return false;
    const V x_new = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    if (!f(t + h, x_new, k7)) return false;
    stats.evaluations += 6;
    const V err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0.0;
    for (int i = 0; i < D; ++i) {
      const double scale = opt.atol + opt.rtol * std::max(std::abs(x(i)), std::abs(x_new(i)));
      norm = std::max(norm, std::abs(err(i)) / scale);
    }
    if (norm <= 1.0) {
      t += h;
      x = x_new;
      k1 = k7;  // first-same-as-last
      ++stats.accepted;
      if (!on_step(t, x)) return true;
    } else {
      ++stats.rejected;
    }
    const double factor = norm > 0.0 ? 0.9 * std::pow(norm, -0.2) : 5.0;
    h = std::min(opt.max_step_s, h * std::clamp(factor, 0.2, 5.0));
    if (h < opt.min_step_s || stats.accepted + stats.rejected >= opt.max_steps) return false;
  }
  return true;
}

}  // namespace ntoa::sim
