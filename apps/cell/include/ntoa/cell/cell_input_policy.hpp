// SPDX-License-Identifier: Apache-2.0
// ntoa/cell/cell_input_policy.hpp - the limits and ages a cell's controller takes its inputs from the bus
// with (app::CellPolicy), the same for ntoa-controller --inputs bus and the simulator's bus runs:
// setpoints within 1 m/s and 50 m/s^2 (the paper's circle starts at full speed: from rest that takes
// 4 v / T, 25 m/s^2 over a 10 ms first segment) inside the box 3 m around the base, knots up to 100 ms
// apart (a planner's lead of several periods, and the knots a lost frame leaves apart); the staleness ages of
// app::CellPolicy's defaults. `perceived`: the cell has a perception, and each obstacle it reports (all but
// the fixtures marked "perceived": false) is a slot that must stay fresh.
#pragma once

#include "ntoa/app/cell_inputs.hpp"
#include "ntoa/cell/cell_config.hpp"

namespace ntoa::cell {

template <typename Scalar>
app::CellPolicy<Scalar> bus_input_policy(const CellConfig& c, bool perceived) {
  app::CellPolicy<Scalar> p;
  p.setpoints = {lit<Scalar>(1.0), lit<Scalar>(50.0), Vector3<Scalar>::Constant(lit<Scalar>(-3.0)),
                 Vector3<Scalar>::Constant(lit<Scalar>(3.0))};
  p.setpoints.max_interval_us = 100000;  // a knot may lie a few 50 Hz periods ahead, a lost one or two between
  p.perceived_slots = 0;
  for (std::size_t k = 0; perceived && k < c.obstacles.size(); ++k) {
    if (c.is_perceived(k)) p.perceived_slots |= 1u << k;
  }
  return p;
}

}  // namespace ntoa::cell
