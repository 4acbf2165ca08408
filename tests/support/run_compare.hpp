// SPDX-License-Identifier: Apache-2.0
// run_compare.hpp - what the simulator tests share to compare two runs of one scene (over the bus and
// direct, say): the options of a discrete run, and the tool's largest distance between the two runs at
// equal sample times.
#pragma once

#include <algorithm>

#include "ntoa/sim/simulator.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

namespace ntoa::test {

inline sim::RunOptions discrete_options(sim::Bus bus, ScalarKind scalar, const sim::FaultSpec& faults = {}) {
  sim::RunOptions o;
  o.mode = sim::Mode::discrete;
  o.bus = bus;
  o.scalar = scalar;
  o.faults = faults;
  return o;
}

inline double max_position_gap_m(const sim::RunResult& a, const sim::RunResult& b) {
  LONGS_EQUAL(static_cast<long>(a.samples.size()), static_cast<long>(b.samples.size()));
  double gap = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    DOUBLES_EQUAL(a.samples[i].t_s, b.samples[i].t_s, 1e-12);
    gap = std::max(gap, (a.samples[i].position_m - b.samples[i].position_m).norm());
  }
  return gap;
}

}  // namespace ntoa::test
