// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/splitmix64.hpp - the simulator's random streams (splitmix64): the same numbers on every
// platform and standard library, so a seed reproduces a run exactly.
//
// A stream starts at a hash of (seed, stream), not at seed * G + stream: with the plain sum, seed s + 1 is
// seed s's sequence shifted by one draw, so neighbouring seeds would give the same faults. The finaliser
// is a bijection with full avalanche, so every seed and every stream starts at an unrelated point of the
// 2^64-long sequence.
#pragma once

#include <cstdint>

namespace ntoa::sim {

// The splitmix64 output function of x + G: a bijection of 64-bit words in which every input bit flips
// each output bit with probability close to 1/2.
constexpr std::uint64_t splitmix64_mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// 64 random bits keyed by (seed, key): a stateless stream for values indexed by time or axis.
constexpr std::uint64_t keyed_random_bits(std::uint64_t seed, std::uint64_t key) {
  return splitmix64_mix(seed ^ splitmix64_mix(key));
}

class SplitMix64 {
 public:
  // `stream` separates the streams of different users of one seed.
  SplitMix64(std::uint64_t seed, std::uint64_t stream) : state_(keyed_random_bits(seed, stream)) {}
  std::uint64_t next() {
    const std::uint64_t z = splitmix64_mix(state_);
    state_ += kGolden;
    return z;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;
  std::uint64_t state_;
};

}  // namespace ntoa::sim
