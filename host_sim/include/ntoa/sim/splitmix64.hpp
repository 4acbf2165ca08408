// ntoa/sim/splitmix64.hpp - the simulator's fault-schedule random stream (splitmix64): the same numbers
// on every platform and standard library, so a seed reproduces a fault run exactly.
#pragma once

#include <cstdint>

namespace ntoa::sim {

class SplitMix64 {
 public:
  // `stream` separates the streams of different users of one seed.
  SplitMix64(std::uint64_t seed, std::uint64_t stream) : state_(seed * kGolden + stream) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += kGolden);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;
  std::uint64_t state_;
};

}  // namespace ntoa::sim
