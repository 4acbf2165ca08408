// SPDX-License-Identifier: Apache-2.0
// scene_result.hpp - what an on-target run of a scene measures (d_m, MAV e, worst SVD sweeps, SysTick ticks
// per step) and the one line it prints, which budget.py parses: "NAME: steps N, min_distance_um D,
// mav_error_nm E, sweeps_max S, ticks_per_step_max M, ticks_per_step_mean A, PASS|FAIL". Shared by the
// closed-loop self-test (selftest.cpp) and the pose-task step (pose_step.cpp).
#pragma once

#include <cstdint>

#include "ntoa/control/step_result.hpp"
#include "selftest_thresholds.hpp"

namespace ntoa::selftest {

struct SceneResult {
  double min_distance_m = 1e9, mav_m = 0;
  double speed_sum_max_radps = 0;  // max over the steps of sum_j |qd_j| (the damper's margin takes it)
  int sweeps = 0;
  bool invalid = false;
  std::uint64_t ticks_max = 0, ticks_sum = 0, steps = 0;

  // One step's result (any scalar, any task) and the SysTick ticks it took.
  template <typename Result>
  void add_step(const Result& s, std::uint64_t ticks) {
    for (int i = 0; i < 3; ++i) {
      const double e = ntoa::to_double(ntoa::math::abs(s.error_m(i)));
      mav_m = e > mav_m ? e : mav_m;
    }
    const double d = ntoa::to_double(s.min_distance_m);
    min_distance_m = d < min_distance_m ? d : min_distance_m;
    sweeps = s.svd_sweeps > sweeps ? s.svd_sweeps : sweeps;
    double speed_sum = 0;
    for (int j = 0; j < s.qd_radps.size(); ++j) speed_sum += ntoa::to_double(ntoa::math::abs(s.qd_radps(j)));
    speed_sum_max_radps = speed_sum > speed_sum_max_radps ? speed_sum : speed_sum_max_radps;
    invalid = invalid || s.status == ntoa::StepStatus::invalid_input;
    ticks_max = ticks > ticks_max ? ticks : ticks_max;
    ticks_sum += ticks;
    ++steps;
  }
  bool passes() const { return passes(kMinDistance_m, kMaxMavError_m); }
  bool passes(double min_distance_m_above, double mav_m_below) const {
    return !invalid && min_distance_m > min_distance_m_above && mav_m < mav_m_below && sweeps < kMaxSweeps;
  }
};

// Prints the scene's line with the program's own print functions (semihosting on target, stdio on a host).
template <typename Print, typename PrintInt>
void print_scene_line(const char* name, const SceneResult& r, bool pass, Print print, PrintInt print_int) {
  print(name);
  print(": steps ");
  print_int(static_cast<long long>(r.steps));
  print(", min_distance_um ");
  print_int(static_cast<long long>(r.min_distance_m * 1e6));
  print(", mav_error_nm ");
  print_int(static_cast<long long>(r.mav_m * 1e9));
  print(", sweeps_max ");
  print_int(r.sweeps);
  print(", ticks_per_step_max ");
  print_int(static_cast<long long>(r.ticks_max));
  print(", ticks_per_step_mean ");
  print_int(static_cast<long long>(r.steps > 0 ? r.ticks_sum / r.steps : 0));
  print(pass ? ", PASS\n" : ", FAIL\n");
}

}  // namespace ntoa::selftest
