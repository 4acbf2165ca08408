// SPDX-License-Identifier: Apache-2.0
// ntoa/control/saturation.hpp - joint-velocity limiting applied after the scheme. The command is scaled
// as a whole by the largest ratio |qd_i| / qd_max_i, so its direction (and hence the direction of the
// task-space motion) is kept; clipping each joint separately would bend the end-effector path.
#pragma once

#include "ntoa/scalar/types.hpp"

namespace ntoa {

// Scales qd in place; returns the factor used (1 when no joint exceeds its limit).
template <typename Scalar, int Joints>
Scalar saturate_uniformly(Vector<Scalar, Joints>& qd_radps, const Vector<Scalar, Joints>& limit_radps) {
  Scalar factor(1);
  for (int i = 0; i < Joints; ++i) {
    const Scalar magnitude = math::abs(qd_radps(i));
    if (magnitude * factor > limit_radps(i)) factor = limit_radps(i) / magnitude;
  }
  if (factor < Scalar(1)) qd_radps *= factor;
  // The factor is rounded: in Q31.32 its error (up to 2^-33) times a huge |qd_i| can leave a joint above
  // its limit (found by the step fuzzer: 0.25 rad/s over for |qd_i| near 2^31). The limit is the hard
  // guarantee, so clamp what rounding left over; the direction changes only by that rounding.
  for (int i = 0; i < Joints; ++i) {
    if (qd_radps(i) > limit_radps(i)) qd_radps(i) = limit_radps(i);
    if (qd_radps(i) < -limit_radps(i)) qd_radps(i) = -limit_radps(i);
  }
  return factor;
}

}  // namespace ntoa
