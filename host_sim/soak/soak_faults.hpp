// SPDX-License-Identifier: Apache-2.0
// soak_faults.hpp (ntoa-soak internals) - the faults the soak makes itself, beside the injector's frame
// faults: its own random schedule (a stream of the seed), an episode's windows of a silenced drive, bus-off,
// a babbling node and crafted out-of-range joint states, and the intruder's frames of the last two.
#pragma once

#include <cstdint>

#include "ntoa/hal/can_port.hpp"
#include "ntoa/sim/splitmix64.hpp"

namespace ntoa::soak {

// The soak's own schedule (silences, bus-off, babble): its own stream of the seed.
class Random {
 public:
  explicit Random(std::uint64_t seed) : rng_(seed, 7) {}
  std::uint64_t next() { return rng_.next(); }
  long in(long lo, long hi) { return lo + static_cast<long>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return rng_.uniform() < p; }

 private:
  sim::SplitMix64 rng_;
};

struct Window {  // a fault active on cycles [start, start + length) of an episode; length 0: none
  long start = 0, length = 0;
  int joint = 0, rate = 0;
  bool active(long c) const { return length > 0 && c >= start && c < start + length; }
};

struct Episode {
  Window silence, bus_off, babble, out_of_range;
};

Episode plan_episode(Random& rnd, int joints);

// A flood of frames with ids outside the message table (a babbling node), up to `rate` per cycle.
void babble(hal::CanPort& port, Random& rnd, int rate, long& sent);

// The crafted states' positions: 7 to 7.9 rad either way, outside every joint range within +-kForgedFromRad
// (resolve_scenes refuses an arm whose range and the loop's margin reach that far) and within the wire's.
constexpr double kForgedFromRad = 7.0;

// A joint state with a valid CRC and this cycle's counter but a position far outside the joint's range,
// sent just before the drive's own frame of the same cycle (which the controller then sees as repeated).
void send_out_of_range(hal::CanPort& port, int joint, std::uint64_t cycle, Random& rnd);

}  // namespace ntoa::soak
