// SPDX-License-Identifier: Apache-2.0
// noise.cpp - the realisation noise delta(t) of eq. (7) as a function of t (noise.hpp): zero, constant,
// sinusoidal, and seeded bounded random noise held piecewise constant; its largest component.
#include "ntoa/sim/noise.hpp"

#include <algorithm>
#include <cmath>

#include "ntoa/enum_names.hpp"
#include "ntoa/sim/splitmix64.hpp"

namespace ntoa::sim {

const char* to_string(NoiseKind k) { return enum_name(k, kNoiseKindNames); }

bool parse_noise_kind(const std::string& text, NoiseKind& out) {
  return enum_from_name(text.c_str(), kNoiseKindNames, out);
}

namespace {
double uniform_pm1(std::uint64_t seed, std::int64_t index, int axis) {
  const std::uint64_t bits =
      keyed_random_bits(seed, static_cast<std::uint64_t>(index) * 3u + static_cast<std::uint64_t>(axis));
  return static_cast<double>(bits >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // [-1, 1)
}
}  // namespace

Vector3<double> NoiseSpec::at(double t_s) const {
  switch (kind) {
    case NoiseKind::zero: return Vector3<double>::Zero();
    case NoiseKind::constant: return constant_mps;
    case NoiseKind::time_varying: {
      Vector3<double> d;
      for (int i = 0; i < 3; ++i) {
        const double phase = frequency_radps(i) * t_s;
        d(i) = amplitude_mps(i) * (cosine ? std::cos(phase) : std::sin(phase));
      }
      return d;
    }
    case NoiseKind::random: {
      const auto index = static_cast<std::int64_t>(std::floor(t_s / random_hold_s));
      return random_bound_mps *
             Vector3<double>(uniform_pm1(seed, index, 0), uniform_pm1(seed, index, 1), uniform_pm1(seed, index, 2));
    }
    case NoiseKind::count: break;
  }
  return Vector3<double>::Zero();
}

double NoiseSpec::max_abs_component() const {
  switch (kind) {
    case NoiseKind::zero: return 0.0;
    case NoiseKind::constant: return constant_mps.cwiseAbs().maxCoeff();
    case NoiseKind::time_varying: return amplitude_mps.cwiseAbs().maxCoeff();
    case NoiseKind::random: return random_bound_mps;
    case NoiseKind::count: break;
  }
  return 0.0;
}

}  // namespace ntoa::sim
