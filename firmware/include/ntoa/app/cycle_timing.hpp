// SPDX-License-Identifier: Apache-2.0
// ntoa/app/cycle_timing.hpp - per-cycle timing of the control loop, measured through the HAL clock and
// kept without heap: compute time (start of the compute phase to the command sent) against a budget,
// and lateness (how far a cycle started after its due time, due = previous start + period). Each has a
// count, a worst value and a 16-bin histogram; a run of consecutive overruns is what trips SAFE_STOP.
#pragma once

#include <array>
#include <cstdint>

namespace ntoa::app {

// Linear bins of `bin_width_us`; the last bin holds everything at or beyond 15 widths.
class Histogram {
 public:
  static constexpr int kBins = 16;

  void set_bin_width(std::uint32_t width_us) { width_us_ = width_us > 0 ? width_us : 1; }
  void add(std::uint32_t value_us) {
    const std::uint32_t index = value_us / width_us_;
    auto& slot = bins_[index < kBins - 1 ? index : kBins - 1];
    if (slot < UINT32_MAX) ++slot;  // saturating: a counter never wraps to a small number
    if (value_us > worst_us_) worst_us_ = value_us;
  }
  std::uint32_t bin(int i) const { return bins_[static_cast<std::size_t>(i)]; }
  std::uint32_t bin_width_us() const { return width_us_; }
  std::uint32_t worst_us() const { return worst_us_; }
  void clear() {
    bins_ = {};
    worst_us_ = 0;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint32_t width_us_ = 1;
  std::uint32_t worst_us_ = 0;
};

struct TimingConfig {
  std::uint32_t period_us = 1000;     // the cycle the loop is scheduled at
  std::uint32_t budget_us = 500;      // compute time allowed per cycle
  std::uint32_t late_after_us = 100;  // a cycle starting later than this past its due time counts as late
  int max_consecutive_overruns = 3;   // this many overruns in a row trip SAFE_STOP
};

class CycleTiming {
 public:
  void configure(const TimingConfig& c) {
    config_ = c;
    compute_.set_bin_width(c.budget_us / 8 > 0 ? c.budget_us / 8 : 1);  // the budget ends at bin 8
    lateness_.set_bin_width(c.period_us / 16 > 0 ? c.period_us / 16 : 1);
    restart();
  }

  // A new cycle starts at `now_us` (the first one defines the schedule).
  void cycle_started(std::uint64_t now_us) {
    if (started_) {
      const std::uint64_t due = last_start_us_ + config_.period_us;
      const std::uint32_t late = now_us > due ? saturate(now_us - due) : 0;
      lateness_.add(late);
      if (late > config_.late_after_us && late_cycles_ < UINT32_MAX) ++late_cycles_;
    }
    started_ = true;
    last_start_us_ = now_us;
  }

  // The compute phase took `elapsed_us`; returns true when the overrun run reached the threshold.
  bool compute_finished(std::uint64_t elapsed_us) {
    const std::uint32_t us = saturate(elapsed_us);
    compute_.add(us);
    if (us <= config_.budget_us) {
      consecutive_overruns_ = 0;
      return false;
    }
    if (overruns_ < UINT32_MAX) ++overruns_;
    return ++consecutive_overruns_ >= config_.max_consecutive_overruns;
  }

  // After a reset the schedule restarts; the counters are kept (they describe the whole run).
  void restart() {
    started_ = false;
    consecutive_overruns_ = 0;
  }

  const Histogram& compute() const { return compute_; }
  const Histogram& lateness() const { return lateness_; }
  std::uint32_t overruns() const { return overruns_; }
  std::uint32_t late_cycles() const { return late_cycles_; }
  const TimingConfig& config() const { return config_; }

 private:
  static std::uint32_t saturate(std::uint64_t v) { return v > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(v); }

  TimingConfig config_{};
  Histogram compute_{}, lateness_{};
  std::uint64_t last_start_us_ = 0;
  bool started_ = false;
  std::uint32_t overruns_ = 0, late_cycles_ = 0;
  int consecutive_overruns_ = 0;
};

}  // namespace ntoa::app
