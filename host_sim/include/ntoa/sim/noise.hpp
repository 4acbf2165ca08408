// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/noise.hpp - the realisation noise delta(t) of the paper's eq. (7), injected by the world:
// zero, constant c, time-varying a_i sin(w_i t) (or cos, the window case of sec. 4.2), and a seeded,
// bounded random noise held piecewise constant, so delta is a deterministic function of t (an adaptive
// integrator may evaluate it at any time, in any order).
#pragma once

#include <array>

#include <cstdint>
#include <string>

#include "ntoa/enum_names.hpp"
#include "ntoa/scalar/types.hpp"

namespace ntoa::sim {

enum class NoiseKind { zero, constant, time_varying, random, count };
inline constexpr EnumNames<NoiseKind> kNoiseKindNames{{"zero", "constant", "time-varying", "random"}};
static_assert(names_complete(kNoiseKindNames), "every NoiseKind has a name");

const char* to_string(NoiseKind k);
bool parse_noise_kind(const std::string& text, NoiseKind& out);

struct NoiseSpec {
  NoiseKind kind = NoiseKind::zero;
  Vector3<double> constant_mps = Vector3<double>::Zero();
  Vector3<double> amplitude_mps = Vector3<double>::Constant(0.2);
  Vector3<double> frequency_radps = Vector3<double>(1.0, 2.0, 3.0);
  bool cosine = false;            // cos instead of sin
  double random_bound_mps = 0.2;  // |delta_i| <= bound, uniform
  double random_hold_s = 1e-3;    // a new random value every hold interval
  std::uint64_t seed = 1;

  Vector3<double> at(double t_s) const;
  // max_tau |delta_i(tau)| over all i: the noise level of Theorem 4's bound.
  double max_abs_component() const;
};

}  // namespace ntoa::sim
