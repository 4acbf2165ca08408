// SPDX-License-Identifier: Apache-2.0
// Random streams: distinct seeds and distinct streams of one seed are independent. The fault schedule of
// a seed is not the schedule of a neighbouring seed shifted by a draw, and the number of faults over 20
// seeds spreads like the binomial it is (standard deviation within a factor 2 of sqrt(n p (1 - p))).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "ntoa/protocol/messages.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/splitmix64.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using namespace ntoa::sim;

std::vector<std::uint64_t> draws(std::uint64_t seed, std::uint64_t stream, int n) {
  SplitMix64 rng(seed, stream);
  std::vector<std::uint64_t> out(static_cast<std::size_t>(n));
  for (auto& v : out) v = rng.next();
  return out;
}

// How many of b's draws also occur among a's (a shifted copy of a stream shares nearly all of them).
long shared_draws(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  const std::set<std::uint64_t> seen(a.begin(), a.end());
  return static_cast<long>(std::count_if(b.begin(), b.end(), [&](std::uint64_t v) { return seen.count(v) > 0; }));
}

// Drops the injector draws over `frames` SYNC frames with drop probability p.
long drops_for_seed(std::uint64_t seed, double p, long frames) {
  FaultSpec spec;
  spec.drop = p;
  spec.seed = seed;
  const int controller = ntoa::protocol::kControllerNode;
  FaultInjector injector(spec, controller, ntoa::Vector<double, 7>::Constant(1.0), 3);
  ntoa::hal::CanFrame sync;
  sync.id = ntoa::protocol::kSyncId;
  sync.fd = true;
  sync.length = ntoa::protocol::kSyncBytes;
  for (long k = 0; k < frames; ++k) {
    sync.data[2] = static_cast<std::uint8_t>(k & 0xFF);
    int ticks = 0;
    injector.on_send(controller, sync, ticks);
  }
  return injector.injected(FaultClass::drop);
}

}  // namespace

TEST_GROUP(RandomStreams){};

TEST(RandomStreams, NeighbouringSeedsAndStreamsShareNoDraws) {
  const auto base = draws(1, 1, 4096);
  for (std::uint64_t seed : {2ull, 3ull, 77ull}) LONGS_EQUAL(0, shared_draws(base, draws(seed, 1, 4096)));
  for (std::uint64_t stream : {0ull, 2ull, 7ull}) LONGS_EQUAL(0, shared_draws(base, draws(1, stream, 4096)));
}

TEST(RandomStreams, FaultCountsOverSeedsSpreadLikeTheBinomial) {
  const double p = 0.001;
  const long frames = 71000;  // about the cyclic frames of a 10 s point run at 1 kHz
  std::vector<double> counts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    counts.push_back(static_cast<double>(drops_for_seed(seed, p, frames)));
  double mean = 0;
  for (double c : counts) mean += c / static_cast<double>(counts.size());
  double var = 0;
  for (double c : counts) var += (c - mean) * (c - mean) / static_cast<double>(counts.size() - 1);
  const double expected_sd = std::sqrt(static_cast<double>(frames) * p * (1 - p));
  const double sd = std::sqrt(var);
  const std::set<double> distinct(counts.begin(), counts.end());
  std::printf(
      "\n  20 seeds, p = %.3f over %ld frames: mean %.1f (expected %.1f), sd %.2f (binomial %.2f), %zu distinct counts",
      p, frames, mean, static_cast<double>(frames) * p, sd, expected_sd, distinct.size());
  CHECK(sd >= expected_sd / 2 && sd <= expected_sd * 2);
  CHECK(std::fabs(mean - static_cast<double>(frames) * p) < 4 * expected_sd / std::sqrt(20.0));
  CHECK(distinct.size() >= 5);
}
