// SPDX-License-Identifier: Apache-2.0
// The closed-loop self-test's pass criteria, shared by the on-target images and their host build so both
// judge by the same numbers: the host's discrete 1 kHz point and window runs reach max-axis MAV 7.4e-6 m
// (double, Q31.32) and 7.4e-6 m (float), d_m 0.072 m and 0.058 m, at most 5 SVD sweeps.
#pragma once

namespace ntoa::selftest {

constexpr double kMinDistance_m = 0.05;    // the paper's safety distance
constexpr double kMaxMavError_m = 1.0e-5;  // max over the axes of max |e_i|
constexpr int kMaxSweeps = 12;             // the SVD's cap: reaching it fails the test
constexpr int kRateHz = 1000;
// The window scene in the damper mode, d_s = 0.065 m (the escape comes to 0.058 m there): judged against d_s
// minus the margin of the run's own joint speeds; it gives way on the task where the window blocks the circle.
constexpr double kDamperSafeDistance_m = 0.065;
constexpr double kMaxCellMavError_m = 0.15;  // the cell scene: the arm gives way to the point (9.7e-2 m on every core)
constexpr double kMaxDamperMavError_m = 6.5e-3;  // host, double: 3.2e-3 m (d_m 0.06516 m, margin 0.79 mm)

}  // namespace ntoa::selftest
