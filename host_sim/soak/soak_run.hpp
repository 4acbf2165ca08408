// SPDX-License-Identifier: Apache-2.0
// soak_run.hpp (ntoa-soak internals) - one soak run: episode after episode of the scenes on the rig (a new
// scene, drives at home and a new fault plan each), every cycle with the episode's faults applied, one period
// on the bus, the cycle judged (soak_checks.hpp, which this file includes at its end) and the operator's
// reset after a stop; then the run's totals and the reports.
#pragma once

#include <sys/resource.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "ntoa/cell/arm_instances.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/soak_judge.hpp"
#include "soak/allocation_counter.hpp"
#include "soak/soak_faults.hpp"
#include "soak/soak_options.hpp"
#include "soak/soak_report.hpp"
#include "soak/soak_rig.hpp"

namespace ntoa::soak {

constexpr long kEpisodeCycles = 12000;  // at 1 kHz one circle (10,001 steps) plus start-up and stops; the path repeats
constexpr long kRecoveryLimit = 1000;   // cycles from reset to OPERATIONAL
constexpr long kStopHold = 20;          // cycles the soak waits in SAFE_STOP / FAULT before the reset

using sim::CycleView;
using sim::FaultTally;
using sim::Soak;

inline long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// What one cycle's episode faults were, for judging the cycle.
struct CycleFaults {
  bool running = false, bus_off_now = false, operational_before = false, inject_range = false;
  std::uint32_t out_of_range_before = 0;
  std::array<long, protocol::kMaxBusJoints> missed_before{}, wrong_sequence_before{};
  std::array<bool, protocol::kMaxBusJoints> operational_at_start{};
};

template <typename Scalar, int J>
class SoakRun {
 public:
  SoakRun(const Options& o, const cell::ArmModel<J>& model, Rig<Scalar, J>& rig)
      : o_(o),
        rig_(rig),
        rnd_(o.seed),
        model_(model),
        spec_(fault_spec(o.seed)),
        injector_(spec_, kController, model_.joint_velocity_max_radps, config_.max_missed_cycles),
        intruder_(rig.cycle.spare_port(0)),
        h_(1.0 / o.rate_hz),
        step_s_(ScalarTraits<Scalar>::from_double(h_)) {
    config_.timing.period_us = cell::loop_period_us(o.rate_hz);
    rig_.cycle.bus().set_fault_hook(&injector_);
  }

  int run() {
    for (long cycle = 0; cycle < o_.cycles; ++cycle, ++episode_cycle_) {
      if ((cycle == 0 || episode_cycle_ == kEpisodeCycles) && !start_episode(cycle)) return 2;
      const CycleFaults f = apply_episode_faults(cycle);
      run_phases(cycle, f);
      judge_cycle(cycle, f);
      follow_and_reset(cycle);
      if ((cycle + 1) % 100000 == 0) {
        std::fprintf(stderr, "soak: %ld / %ld cycles, %ld stops, %ld violations\n", cycle + 1, o_.cycles, s_.stops,
                     s_.violations);
      }
    }
    finish();
    return write_reports(s_, o_);
  }

 private:
  static sim::FaultSpec fault_spec(std::uint64_t seed) {
    sim::FaultSpec spec;
    spec.drop = spec.corrupt = 0.002;
    spec.delay = spec.duplicate = spec.reorder = 0.001;
    spec.seed = seed;
    return spec;
  }

  // A new episode: the next scene, drives at home, a new fault plan.
  bool start_episode(long cycle) {
    auto& s = s_;
    auto& rig = rig_;
    if (cycle > 0 && s.rss_after_first_kb == 0) {
      s.rss_after_first_kb = peak_rss_kb();
      allocations_at_first_episode_ = allocations_so_far();
    }
    scene_ = &o_.scenes[static_cast<std::size_t>(s.episodes) % o_.scenes.size()];
    path_steps_ = std::lround(scene_->path.duration_s / h_);
    ObstacleSet<Scalar, cell::kMaxObstacles> obstacles;
    for (const auto& ob : scene_->obstacles) obstacles.add(ob.template cast<Scalar>());
    const SchemeParams<double> params = scene_->loop_params(SchemeKind::ntoa, o_.rate_hz);
    const ConfigStatus status =
        rig.loop().configure(model_.template cast<Scalar>(), params.template cast<Scalar>(), obstacles, config_);
    if (status != ConfigStatus::ok) {
      const bool loop_field = status == ConfigStatus::invalid_loop_config;
      std::fprintf(stderr, "ntoa-soak: %s: the controller's configuration was refused: %s%s%s\n", scene_->name.c_str(),
                   ntoa::to_string(status), loop_field ? ", " : "",
                   loop_field ? app::to_string(rig.loop().refused_field()) : "");
      return false;
    }
    rig.cycle.bus().set_bus_state(hal::BusState::error_active);
    home_drives(rig, model_, Vector<double, J>(scene_->theta0_rad));
    ep_ = plan_episode(rnd_, J);
    ++s.episodes;
    episode_cycle_ = 0;
    k_traj_ = -1;
    reset_at_ = cycle;
    silence_started_ = -1;
    return true;
  }

  CycleFaults apply_episode_faults(long cycle) {
    auto& s = s_;
    auto& rig = rig_;
    auto& ep = ep_;
    const long episode_cycle = episode_cycle_;
    CycleFaults f;
    // What this cycle's frame faults will be judged against (judge_frame_faults).
    injector_.clear_frame_faults();
    rig.controller_tap.begin_cycle(cycle);
    for (auto& tap : rig.drive_taps) tap.begin_cycle(cycle);
    for (int j = 0; j < J; ++j) {
      f.missed_before[static_cast<std::size_t>(j)] = rig.cycle.drive(j).counters().commands_missed;
      f.wrong_sequence_before[static_cast<std::size_t>(j)] = rig.cycle.drive(j).counters().wrong_sequence;
      f.operational_at_start[static_cast<std::size_t>(j)] =
          rig.cycle.drive(j).nmt_state() == protocol::NmtState::operational;
    }
    if (ep.silence.length > 0) {
      auto& d = rig.cycle.drive(ep.silence.joint - 1);
      if (episode_cycle == ep.silence.start) {
        d.set_silent(true);
        injector_.count_silence();
        // Judged when the loop was running; a drive silenced during a stop is found at the next start-up.
        silence_started_ = rig.loop().state() == app::LoopState::operational ? cycle : -1;
        if (silence_started_ >= 0) ++s.classes[sim::SoakFault::silence].injected;
      }
      if (episode_cycle == ep.silence.start + ep.silence.length) d.set_silent(false);
    }
    f.running =
        rig.loop().state() == app::LoopState::operational || rig.loop().state() == app::LoopState::waiting_for_drives;
    if (ep.bus_off.length > 0 && episode_cycle == ep.bus_off.start) {
      rig.cycle.bus().set_bus_state(hal::BusState::bus_off);
      if (f.running) ++s.classes[sim::SoakFault::bus_off].injected;  // a loop already stopped has nothing to latch
    }
    if (ep.bus_off.length > 0 && episode_cycle == ep.bus_off.start + ep.bus_off.length)
      rig.cycle.bus().set_bus_state(hal::BusState::error_active);
    f.bus_off_now = ep.bus_off.active(episode_cycle);
    f.operational_before = rig.loop().state() == app::LoopState::operational;
    f.out_of_range_before = rig.loop().rejected(app::Reject::out_of_range);
    f.inject_range = ep.out_of_range.active(episode_cycle) && !f.bus_off_now && f.operational_before;
    return f;
  }

  // One period on the bus, with the episode's intruder frames between SYNC and the drives' answers.
  void run_phases(long cycle, const CycleFaults& f) {
    auto& rig = rig_;
    auto& ep = ep_;
    const long episode_cycle = episode_cycle_;
    const double t = static_cast<double>(k_traj_ < 0 ? 0 : k_traj_ % (path_steps_ + 1)) * h_;  // the path repeats
    rig.clock.set_us(static_cast<std::uint64_t>(cycle) * config_.timing.period_us);
    rig.cycle.start_cycle();
    if (ep.babble.active(episode_cycle) && !f.bus_off_now) {
      if (episode_cycle == ep.babble.start) {
        babble_unknown_before_ = rig.loop().rejected(app::Reject::unknown_id);
        babble_sent_before_ = babble_sent_;
      }
      babble(intruder_, rnd_, ep.babble.rate, babble_sent_);
    }
    if (f.inject_range) {  // delivered as crafted: the frame faults are the injector's, this is another class
      rig.cycle.bus().set_fault_hook(nullptr);
      send_out_of_range(intruder_, ep.out_of_range.joint, rig.loop().cycles(), rnd_);
      rig.cycle.bus().set_fault_hook(&injector_);
    }
    rig.cycle.drives_answer();
    rig.cycle.compute(scalar_cast<Scalar>(scene_->path.position_m(t)),
                      scalar_cast<Scalar>(scene_->path.velocity_mps(t)), step_s_);
    rig.controller_tap.settle();  // its read is bounded: the last frame read may be followed by no request
    rig.cycle.drives_read();
    hal::CanFrame drain;
    while (intruder_.receive(drain) == hal::CanStatus::ok) {
    }
    rig.cycle.advance(h_, Vector<double, J>::Zero());
  }

  // In soak_checks.hpp: each cycle judged (its frame faults, the command, the counters), the episode's own
  // faults detected, and the run's totals (every injected fault accounted for, where the receivers count it).
  void judge_cycle(long cycle, const CycleFaults& f);
  void judge_episode_faults(long cycle, const CycleFaults& f);
  void finish();

  // Trajectory, stops and the operator's reset.
  void follow_and_reset(long cycle) {
    auto& s = s_;
    auto& rig = rig_;
    if (rig.loop().state() == app::LoopState::operational) {
      if (k_traj_ < 0) k_traj_ = 0;
      ++k_traj_;
      if (reset_at_ >= 0) {
        const long took = cycle - reset_at_;
        s.worst_recovery = took > s.worst_recovery ? took : s.worst_recovery;
        if (took > kRecoveryLimit) s.violation(cycle, "no recovery within the limit after reset");
        reset_at_ = -1;
      }
      stopped_for_ = 0;
    } else if (rig.loop().state() == app::LoopState::safe_stop || rig.loop().state() == app::LoopState::fault) {
      if (stopped_for_++ == 0) ++s.stops;
      const bool fault_active = ep_.silence.active(episode_cycle_) || ep_.bus_off.active(episode_cycle_);
      if (stopped_for_ >= kStopHold && !fault_active) {
        rig.loop().reset();
        ++s.recoveries;
        reset_at_ = cycle;
        stopped_for_ = 0;
      }
    }
  }

  const Options& o_;
  Rig<Scalar, J>& rig_;
  Soak s_;
  Random rnd_;
  const cell::ArmModel<J> model_;
  app::LoopConfig config_;
  sim::FaultSpec spec_;
  sim::FaultInjector injector_;
  hal::CanPort& intruder_;
  const cell::CellConfig* scene_ = nullptr;  // this episode's, one of o_.scenes
  long path_steps_ = 0;
  const double h_;  // the period, s
  const Scalar step_s_;
  long allocations_at_first_episode_ = -1;
  Episode ep_;
  long episode_cycle_ = 0, k_traj_ = -1, stopped_for_ = 0, reset_at_ = -1, silence_started_ = -1;
  long babble_sent_ = 0, babble_sent_before_ = 0;
  bool sync_fault_before_ = false;
  std::uint32_t babble_unknown_before_ = 0;
  std::uint64_t last_cycles_ = 0;
  std::uint32_t last_rejected_ = 0;
};

template <typename Scalar, int J>
int run_soak(const Options& o, const cell::ArmModel<J>& model) {
  static Rig<Scalar, J> rig;
  return SoakRun<Scalar, J>(o, model, rig).run();
}

}  // namespace ntoa::soak

#include "soak/soak_checks.hpp"  // IWYU pragma: export
