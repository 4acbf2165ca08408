// The closed-loop self-test's pass criteria, shared by the on-target images and their host build so both
// judge by the same numbers: the host's discrete 1 kHz point and window runs reach max-axis MAV 7.4e-6 m
// (double, Q31.32) and 7.4e-6 m (float), d_m 0.072 m and 0.058 m, at most 5 SVD sweeps.
#pragma once

namespace ntoa::selftest {

constexpr double kMinDistance_m = 0.05;    // the paper's safety distance
constexpr double kMaxMavError_m = 1.0e-5;  // max over the axes of max |e_i|
constexpr int kMaxSweeps = 12;             // the SVD's cap: reaching it fails the test
constexpr int kRateHz = 1000;

}  // namespace ntoa::selftest
