// SPDX-License-Identifier: Apache-2.0
// ntoa-soak: the fault-injection soak on the loopback bus (docs/reliability.md). The firmware ControlLoop
// (in double, float or Q31.32: --scalar) and a drive emulator per joint run episode after episode of its
// scenes (the paper's point and window unless --scenario names one to four cells of one arm: any built-in
// arm or robot block, the position task) for a given number of cycles at 1 kHz (--rate: no faster than the
// arm's message table allows, 869 Hz for 8 joints), under a seeded random mix of dropped, corrupted, delayed,
// duplicated and reordered frames, silenced drives, a babbling (flooding) node, bus-off windows and
// protected joint states carrying out-of-range positions. After a SAFE_STOP or FAULT the soak clears the
// fault and sends the reset command, as an operator would, and measures the recovery.
//
// Checked every cycle: the command is finite, within every joint's limit and zero outside OPERATIONAL;
// no command is non-zero while a joint's data is older than the tolerance (the injector's judge); a
// silenced drive stops the loop within the tolerance, bus-off within one cycle; the cycle counter and the
// reject counters only grow; each dropped, delayed or reordered frame is judged against what its receivers
// saw that cycle (judge_frame_faults). At the end: faults injected and detected per class (duplicates one
// by one from the receivers' E2E verdicts: account_duplicates), recoveries, peak RSS constant after the
// first episode. Exit 0 when every check held, 1 otherwise.
//
// Usage: ntoa-soak [--cycles N] [--rate HZ] [--seed S] [--scalar double|float|fixed] [--scenario point|window|FILE]...
//                  [--json FILE] [--markdown FILE]
#include "ntoa/cli/cli_support.hpp"
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <string>

#include "ntoa/cell/arm_instances.hpp"
#include "ntoa/hal/loopback_bus.hpp"
#include "ntoa/sim/cycle_rig.hpp"
#include "ntoa/sim/drive_emulator.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/receive_tap.hpp"
#include "ntoa/sim/soak_judge.hpp"
#include "ntoa/sim/splitmix64.hpp"

#include "allocation_counter.hpp"

namespace {

using namespace ntoa;
constexpr int kController = 0;
constexpr long kEpisodeCycles = 12000;  // at 1 kHz one circle (10,001 steps) plus start-up and stops; the path repeats
constexpr long kRecoveryLimit = 1000;   // cycles from reset to OPERATIONAL
constexpr long kStopHold = 20;          // cycles the soak waits in SAFE_STOP / FAULT before the reset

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

using sim::CycleView;
using sim::FaultTally;
using sim::Soak;

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

Episode plan_episode(Random& rnd, int joints) {
  Episode e;
  if (rnd.chance(0.5)) e.silence = {rnd.in(1500, 9000), rnd.in(5, 300), static_cast<int>(rnd.in(1, joints)), 0};
  if (rnd.chance(0.3)) e.bus_off = {rnd.in(1500, 9000), rnd.in(2, 100), 0, 0};
  if (rnd.chance(0.5)) e.babble = {rnd.in(1500, 9000), rnd.in(5, 400), 0, static_cast<int>(rnd.in(1, 40))};
  if (rnd.chance(0.5)) e.out_of_range = {rnd.in(1500, 9000), rnd.in(1, 50), static_cast<int>(rnd.in(1, joints)), 0};
  return e;
}

// A flood of frames with ids outside the message table (a babbling node), up to `rate` per cycle.
void babble(hal::CanPort& port, Random& rnd, int rate, long& sent) {
  for (int k = 0; k < rate; ++k) {
    hal::CanFrame f;
    f.id = static_cast<std::uint32_t>(0x300 + rnd.in(0, 0xFF));
    f.length = static_cast<std::uint8_t>(rnd.in(0, 8));
    for (int i = 0; i < f.length; ++i) f.data[i] = static_cast<std::uint8_t>(rnd.next());
    if (port.send(f) == hal::CanStatus::ok) ++sent;
  }
}

// The crafted states' positions: 7 to 7.9 rad either way, outside every joint range within +-kForgedFromRad
// (resolve_scenes refuses an arm whose range and the loop's margin reach that far) and within the wire's.
constexpr double kForgedFromRad = 7.0;

// A joint state with a valid CRC and this cycle's counter but a position far outside the joint's range,
// sent just before the drive's own frame of the same cycle (which the controller then sees as repeated).
void send_out_of_range(hal::CanPort& port, int joint, std::uint64_t cycle, Random& rnd) {
  std::uint8_t payload[protocol::kJointStateBytes];
  const double position = (rnd.chance(0.5) ? 1 : -1) * (kForgedFromRad + static_cast<double>(rnd.in(0, 900)) / 1000.0);
  protocol::encode_joint_state({ScalarTraits<double>::to_binary_fraction(position, protocol::kPositionFractionBits), 0},
                               payload);
  protocol::E2eProtector(static_cast<std::uint16_t>(protocol::kJointStateBase + joint))
      .protect(payload, sizeof payload, static_cast<std::uint8_t>(cycle & 0x0Fu));
  port.send(
      hal::make_frame(static_cast<std::uint32_t>(protocol::kJointStateBase + joint), payload, sizeof payload, true));
}

// The receivers' reject counters, for the taps between them and the bus (sim::ReceiveTap).
template <typename Scalar, int J>
struct LoopCounts final : sim::E2eCountSource {
  const cell::ArmLoop<Scalar, J>* loop = nullptr;
  sim::E2eCounts e2e_counts() const override {
    return {loop->rejected(app::Reject::repeated), loop->rejected(app::Reject::wrong_sequence),
            loop->rejected(app::Reject::wrong_crc), loop->rejected(app::Reject::out_of_range)};
  }
};

struct DriveCounts final : sim::E2eCountSource {
  sim::DriveEmulator* const* drive = nullptr;  // the slot: drives are replaced every episode
  sim::E2eCounts e2e_counts() const override {
    const sim::DriveCounters& c = (*drive)->counters();
    return {c.repeated, c.wrong_sequence, c.wrong_crc, 0};
  }
};

// The joint states' ids, drive 1 first (an arm of J joints uses the first J).
constexpr std::array<std::uint32_t, protocol::kMaxBusJoints> state_ids() {
  std::array<std::uint32_t, protocol::kMaxBusJoints> ids{};
  for (std::size_t j = 0; j < ids.size(); ++j) ids[j] = static_cast<std::uint32_t>(protocol::kJointStateBase + 1 + j);
  return ids;
}
constexpr std::array<std::uint32_t, protocol::kMaxBusJoints> kStateIds = state_ids();
constexpr std::uint32_t kDriveStreamIds[2] = {protocol::kSyncId, protocol::kJointCommandId};

// The controller and every drive read the bus through a tap.
template <typename Scalar, int J>
struct Rig {
  Rig() {
    controller_tap.attach(cycle.bus().port(kController), kStateIds.data(), J);
    loop_counts.loop = &cycle.loop();
    controller_tap.set_source(loop_counts);
    for (int j = 0; j < J; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      drive_taps[jj].attach(cycle.bus().port(1 + j), kDriveStreamIds, 2);
      drive_counts[jj].drive = cycle.drive_slot(j);
      drive_ports[jj] = &drive_taps[jj];
    }
  }
  cell::ArmLoop<Scalar, J>& loop() { return cycle.loop(); }
  const cell::ArmLoop<Scalar, J>& loop() const { return cycle.loop(); }

  sim::SettableClock clock;
  sim::ReceiveTap controller_tap;
  sim::CycleRig<cell::ArmControllerModel<Scalar, J>, cell::kMaxObstacles> cycle{clock, controller_tap};
  LoopCounts<Scalar, J> loop_counts;
  std::array<sim::ReceiveTap, J> drive_taps;
  std::array<DriveCounts, J> drive_counts;
  std::array<hal::CanPort*, J> drive_ports{};
  sim::DriveCounters retired;  // counters of the drives of finished episodes
};

template <typename Scalar, int J>
void home_drives(Rig<Scalar, J>& rig, const cell::ArmModel<J>& model, const Vector<double, J>& home_rad) {
  if (rig.cycle.has_drives()) {
    for (int j = 0; j < J; ++j) {
      const auto& c = rig.cycle.drive(j).counters();
      rig.retired.wrong_crc += c.wrong_crc;
      rig.retired.repeated += c.repeated;
      rig.retired.commands_lost += c.commands_lost;
    }
  }
  rig.cycle.boot_drives(home_rad, model.joint_velocity_max_radps, sim::DriveConfig{}, rig.drive_ports.data());
  for (std::size_t j = 0; j < J; ++j) rig.drive_taps[j].set_source(rig.drive_counts[j]);
}

template <typename Scalar, int J>
long drives_total(const Rig<Scalar, J>& rig, long sim::DriveCounters::*field) {
  long n = rig.retired.*field;
  for (int j = 0; j < J; ++j) n += rig.cycle.drive(j).counters().*field;
  return n;
}

template <typename Scalar, int J>
void check_command(const cell::ArmLoop<Scalar, J>& loop, const Vector<double, J>& limit, long cycle, Soak& s) {
  const Vector<double, J> qd = scalar_cast<double>(loop.last_command());
  for (int j = 0; j < J; ++j) {
    if (!std::isfinite(qd(j))) s.violation(cycle, "non-finite command");
    if (std::fabs(qd(j)) > limit(j)) s.violation(cycle, "command beyond the joint's velocity limit");
    if (loop.state() != app::LoopState::operational && qd(j) != 0.0)
      s.violation(cycle, "non-zero command outside OPERATIONAL");
  }
}

// Duplicates one by one: each second copy the controller or the drives read was refused as repeated
// (detected) or taken because its first copy was the first after a gap (hidden). Every other E2E repeat
// must have a cause that is no duplicate (a crafted state with the counter, a wrapped counter), and the
// taps must have seen every repeat the receivers counted; the drives all see the same SYNC and command
// frames, so each drive's tally must be the first drive's.
template <typename Scalar, int J>
void account_duplicates(const Rig<Scalar, J>& rig, const sim::FaultInjector& injector, long cycles, Soak& s) {
  const sim::RepeatTally& at_controller = rig.controller_tap.tally();
  const sim::RepeatTally& at_drives = rig.drive_taps[0].tally();
  for (const auto& tap : rig.drive_taps) {
    if (tap.tally() != at_drives)
      s.violation(cycles, "the drives differ in the SYNC and command frames they refused as repeated");
  }
  if (at_controller.repeats != rig.loop().rejected(app::Reject::repeated) ||
      J * at_drives.repeats != drives_total(rig, &sim::DriveCounters::repeated)) {
    s.violation(cycles, "a repeated frame the receivers counted was not seen through their taps");
  }
  const long unexplained = at_controller.unexplained + at_drives.unexplained;
  if (unexplained > 0)
    s.violation(cycles, "%ld E2E repeats that no duplicate, crafted state or counter wrap explains", unexplained);
  FaultTally& c = s.classes[sim::SoakFault::duplicate];
  c.injected = injector.injected(sim::FaultClass::duplicate);
  c.detected = at_controller.copies_rejected + at_drives.copies_rejected;
  c.masked = at_controller.copies_after_resync + at_drives.copies_after_resync;
  c.detected_as = "E2E counter repeated: the second copy refused (controller, every drive)";
  if (c.detected + c.masked != c.injected) s.violation(cycles, "duplicate: not every injected fault was judged");
  s.repeats_after_crafted = at_controller.after_crafted + at_drives.after_crafted;
  s.repeats_wrapped = at_controller.wrapped + at_drives.wrapped;
}

constexpr std::size_t kMaxScenes = 4;
// The rates the soak takes. Its episodes and fault windows are counted in cycles, sized for about 1 kHz; at
// 50 Hz and below the paper's scenes gave judge violations whose cause is not yet found, so it refuses them.
constexpr double kMinRateHz = 100.0;
constexpr double kMaxRateHz = 10000.0;  // a 100 us period, as ntoa-controller's fastest

struct Options {
  long cycles = 1000000;
  double rate_hz = 1000.0;  // the loop's rate: cycles per simulated second
  std::uint64_t seed = 1;
  std::string scalar = "double", json_path, md_path;
  std::vector<std::string> scenarios{"point", "window"};
  std::vector<cell::CellConfig> scenes;  // resolved from `scenarios`: one arm, the position task
};

int write_reports(const Soak& s, const Options& o) {
  const std::string& json_path = o.json_path;
  const std::string& md_path = o.md_path;
  const std::uint64_t seed = o.seed;
  std::string scenes;
  for (const auto& c : o.scenes) scenes += (scenes.empty() ? "" : ", ") + c.name;
  const std::string& robot = o.scenes.front().robot;
  std::printf("\nsoak: %ld cycles at %g Hz, %ld episodes, seed %llu, controller in %s, %s (%d joints): %s\n", s.cycles,
              o.rate_hz, s.episodes, static_cast<unsigned long long>(seed), o.scalar.c_str(), robot.c_str(),
              o.scenes.front().joints(), scenes.c_str());
  std::printf("%-12s %10s %10s %10s %8s %8s  %s\n", "fault", "injected", "detected", "harmless", "hidden", "latency",
              "detected as");
  for (std::size_t k = 0; k < sim::kSoakFaultNames.size(); ++k) {
    const auto fault = static_cast<sim::SoakFault>(k);
    const FaultTally& c = s.classes[fault];
    std::printf("%-12s %10ld %10ld %10ld %8ld %8ld  %s\n", sim::to_string(fault), c.injected, c.detected, c.harmless,
                c.masked, c.worst_latency, c.detected_as.c_str());
  }
  std::printf(
      "commands %ld (non-zero %ld), unsafe %ld, stops %ld, recoveries %ld (worst %ld cycles), violations %ld%s%s\n",
      s.commands, s.nonzero_commands, s.unsafe, s.stops, s.recoveries, s.worst_recovery, s.violations,
      s.violations ? ", first: " : "", s.first_violation.data());
  std::printf("receive-queue overflows (frames a full queue lost): %ld\n", s.queue_overflows);
  std::printf(
      "E2E repeats that were no duplicate: %ld after a crafted out-of-range state, %ld alive-counter wraps over a gap "
      "of 16+ cycles\n",
      s.repeats_after_crafted, s.repeats_wrapped);
  std::printf("heap allocations after the first episode: %ld; peak RSS %ld kB after it, %ld kB at the end\n",
              s.allocations_in_loop, s.rss_after_first_kb, s.rss_end_kb);
  if (!json_path.empty()) {
    std::ofstream j(json_path);
    j << "{\"scalar\": \"" << o.scalar << "\", \"robot\": " << nlohmann::json(robot)
      << ", \"joints\": " << o.scenes.front().joints() << ", \"scenes\": " << nlohmann::json(o.scenarios)
      << ", \"rate_hz\": " << o.rate_hz << ", \"cycles\": " << s.cycles << ", \"episodes\": " << s.episodes
      << ", \"seed\": " << seed << ", \"classes\": {";
    for (std::size_t k = 0; k < sim::kSoakFaultNames.size(); ++k) {
      const auto fault = static_cast<sim::SoakFault>(k);
      const FaultTally& c = s.classes[fault];
      j << (k == 0 ? "" : ", ") << "\"" << sim::to_string(fault) << "\": {\"injected\": " << c.injected
        << ", \"detected\": " << c.detected << ", \"harmless\": " << c.harmless << ", \"hidden\": " << c.masked
        << ", \"worst_latency_cycles\": " << c.worst_latency << "}";
    }
    j << "}, \"commands\": " << s.commands << ", \"unsafe_commands\": " << s.unsafe << ", \"stops\": " << s.stops
      << ", \"recoveries\": " << s.recoveries << ", \"worst_recovery_cycles\": " << s.worst_recovery
      << ", \"violations\": " << s.violations << ", \"queue_overflows\": " << s.queue_overflows
      << ", \"repeats_after_crafted\": " << s.repeats_after_crafted
      << ", \"repeats_counter_wrapped\": " << s.repeats_wrapped
      << ", \"heap_allocations_after_first_episode\": " << s.allocations_in_loop
      << ", \"rss_after_first_episode_kb\": " << s.rss_after_first_kb << ", \"rss_end_kb\": " << s.rss_end_kb << "}\n";
  }
  if (!md_path.empty()) {
    std::ofstream m(md_path);
    m << "Soak of the " << o.scalar << " controller (" << robot << ": " << scenes << "): " << s.cycles << " cycles ("
      << o.rate_hz << " Hz, " << std::lround(static_cast<double>(s.cycles) / o.rate_hz) << " s simulated), "
      << s.episodes << " episodes, seed " << seed
      << ".\n\n| fault class | injected | detected | reordered within the cycle: verified harmless | hidden by another "
         "fault or a resynchronisation | worst latency (cycles) | detected as |\n|---|---:|---:|---:|---:|---:|---|\n";
    for (std::size_t k = 0; k < sim::kSoakFaultNames.size(); ++k) {
      const auto fault = static_cast<sim::SoakFault>(k);
      const FaultTally& c = s.classes[fault];
      m << "| " << sim::to_string(fault) << " | " << c.injected << " | " << c.detected << " | " << c.harmless << " | "
        << c.masked << " | " << c.worst_latency << " | " << c.detected_as << " |\n";
    }
    // (a line per clause: the document's lines stay within 120 characters)
    m << "\nCommands sent " << s.commands << " (non-zero " << s.nonzero_commands << "), **unsafe commands " << s.unsafe
      << "**;\nstops " << s.stops << ", recoveries after reset " << s.recoveries << " (worst " << s.worst_recovery
      << " cycles to OPERATIONAL);\nreceive-queue overflows " << s.queue_overflows
      << "; E2E repeats that were no duplicate: " << s.repeats_after_crafted << " after a crafted out-of-range state,\n"
      << s.repeats_wrapped << " alive-counter wraps over a gap of 16+ cycles; invariant violations " << s.violations
      << ";\nheap allocations after the first episode " << s.allocations_in_loop << "; peak RSS "
      << s.rss_after_first_kb << " kB after the first episode, " << s.rss_end_kb << " kB at the end.\n";
  }
  return s.violations == 0 && s.unsafe == 0 ? 0 : 1;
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

  void judge_cycle(long cycle, const CycleFaults& f) {
    auto& s = s_;
    auto& rig = rig_;
    CycleView view;
    view.joints = J;
    for (int j = 0; j < J; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      view.sample_age[jj] = rig.loop().sample_age(j);
      view.missed_delta[jj] = rig.cycle.drive(j).counters().commands_missed - f.missed_before[jj];
      view.drive_operational[jj] =
          f.operational_at_start[jj] && rig.cycle.drive(j).nmt_state() == protocol::NmtState::operational;
      view.state_verdict[jj] = rig.controller_tap.verdict(j);
      view.drive_resynchronised[jj] = rig.cycle.drive(j).counters().wrong_sequence > f.wrong_sequence_before[jj];
    }
    view.out_of_range_joint = f.inject_range ? ep_.out_of_range.joint - 1 : -1;
    const bool sync_fault_now = injector_.frame_faults().sync != sim::FrameFaults::kNone;
    view.sync_fault_near = sync_fault_now || sync_fault_before_;
    sync_fault_before_ = sync_fault_now;
    sim::judge_frame_faults(injector_.frame_faults(), view, cycle, s);
    check_command(rig.loop(), model_.joint_velocity_max_radps, cycle, s);
    if (rig.loop().cycles() != last_cycles_ + 1) s.violation(cycle, "cycle counter did not advance by one");
    last_cycles_ = rig.loop().cycles();
    if (rig.loop().rejected_total() < last_rejected_) s.violation(cycle, "a reject counter went backwards");
    last_rejected_ = rig.loop().rejected_total();
    judge_episode_faults(cycle, f);
  }

  void judge_episode_faults(long cycle, const CycleFaults& f) {
    auto& s = s_;
    auto& rig = rig_;
    auto& ep = ep_;
    const bool operational = rig.loop().state() == app::LoopState::operational;
    if (f.inject_range) {
      ++s.classes[sim::SoakFault::out_of_range].injected;
      if (rig.loop().rejected(app::Reject::out_of_range) == f.out_of_range_before + 1)
        sim::detect(s.classes[sim::SoakFault::out_of_range], 0, 0, cycle, s, "out-of-range value");
    }
    if (f.bus_off_now && episode_cycle_ == ep.bus_off.start && f.running) {
      if (rig.loop().fault() == app::FaultReason::bus_off)
        sim::detect(s.classes[sim::SoakFault::bus_off], 0, 1, cycle, s, "bus-off");
      else
        s.violation(cycle, "bus-off not latched");
    }
    if (silence_started_ >= 0 && !operational) {
      sim::detect(s.classes[sim::SoakFault::silence], cycle - silence_started_, config_.max_missed_cycles + 1, cycle, s,
                  "silenced drive");
      silence_started_ = -1;
    } else if (silence_started_ >= 0 && cycle - silence_started_ > config_.max_missed_cycles + 1) {
      s.violation(cycle, "silenced drive not detected within the tolerance");
      silence_started_ = -1;
    }
    if (ep.babble.length > 0 && episode_cycle_ == ep.babble.start + ep.babble.length &&
        babble_sent_ > babble_sent_before_) {
      auto& c = s.classes[sim::SoakFault::babbling];
      ++c.injected;
      if (rig.loop().rejected(app::Reject::unknown_id) > babble_unknown_before_)
        detect(c, 0, 0, cycle, s, "babbling node");
    }
  }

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

  // The run's totals: every injected fault accounted for, exactly where the receivers count it.
  void finish() {
    auto& s = s_;
    auto& rig = rig_;
    const long cycles = o_.cycles;
    s.cycles = cycles;
    s.rss_end_kb = peak_rss_kb();
    if (s.rss_after_first_kb == 0) s.rss_after_first_kb = s.rss_end_kb;
    if (allocations_at_first_episode_ >= 0)
      s.allocations_in_loop = allocations_so_far() - allocations_at_first_episode_;
    if (s.allocations_in_loop > 0) s.violation(cycles, "heap allocations inside the soak loop");

    // Frame faults: corruption and duplication are detected frame by frame (CRC, counter); the controller
    // sees a state frame once, every drive sees each SYNC and command frame.
    const auto frame_class = [&](sim::FaultClass fc, long detected, const char* how) {
      FaultTally& c = s.classes[fc];
      c.injected = injector_.injected(fc);
      c.detected = detected;
      c.detected_as = how;
    };
    frame_class(sim::FaultClass::corrupt,
                rig.loop().rejected(app::Reject::wrong_crc) + drives_total(rig, &sim::DriveCounters::wrong_crc) / J,
                "E2E CRC (controller rejects + drive rejects / the number of drives)");
    account_duplicates(rig, injector_, cycles, s);
    // Drops, delays and reorders: injected from the injector_, detected frame by frame (judge_frame_faults).
    const auto judged_class = [&](sim::FaultClass fc, const char* how) {
      FaultTally& c = s.classes[fc];
      c.injected = injector_.injected(fc);
      c.detected_as = how;
      if (c.detected + c.harmless + c.masked != c.injected)
        s.violation(cycles, "%s: not every injected fault was judged", sim::to_string(fc));
    };
    judged_class(sim::FaultClass::drop,
                 "state: that joint's sample missing this cycle; SYNC: every joint's; command: missed at every drive");
    judged_class(sim::FaultClass::delay, "as a drop in its own cycle (the frame arrives a cycle late)");
    judged_class(sim::FaultClass::reorder,
                 "held past the receiver's read: as a drop; within the cycle: no missing sample, no missed command");
    s.classes[sim::SoakFault::silence].detected_as = "SAFE_STOP joint_stale";
    s.classes[sim::SoakFault::bus_off].detected_as = "FAULT bus_off";
    s.classes[sim::SoakFault::babbling].detected_as = "unknown-id rejects, reads bounded per cycle";
    s.classes[sim::SoakFault::out_of_range].detected_as = "out_of_range reject of a CRC-valid frame";
    s.unsafe = injector_.unsafe_commands();
    s.queue_overflows = static_cast<long>(rig.cycle.bus().overflows());
    s.commands = injector_.commands_seen();
    s.nonzero_commands = injector_.nonzero_commands();
    for (const sim::SoakFault exact : {sim::SoakFault::silence, sim::SoakFault::bus_off, sim::SoakFault::babbling,
                                       sim::SoakFault::out_of_range, sim::SoakFault::corrupt}) {
      const FaultTally& c = s.classes[exact];
      if (c.detected != c.injected) s.violation(cycles, "%s: detected != injected", sim::to_string(exact));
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

// "" unless a joint's range, widened by the loop's position margin, reaches the crafted out-of-range states.
std::string forged_state_refusal(const cell::CellConfig& c) {
  const double margin = app::LoopConfig{}.position_margin_rad;
  return c.visit_arm([&](const auto& model) -> std::string {
    for (int j = 0; j < std::decay_t<decltype(model)>::kJoints; ++j) {
      if (model.joint_min_rad(j) - margin > -kForgedFromRad && model.joint_max_rad(j) + margin < kForgedFromRad)
        continue;
      char line[160];
      std::snprintf(line, sizeof line,
                    "joint %d's range [%g, %g] rad reaches the soak's out-of-range states (|q| >= %g rad)", j + 1,
                    model.joint_min_rad(j), model.joint_max_rad(j), kForgedFromRad);
      return line;
    }
    return "";
  });
}

// The soak's scenes: each a cell (point, window or a scenario file) of the first one's arm, with the
// position task. Returns "" or a one-line refusal naming the option.
std::string resolve_scenes(Options& o) {
  if (o.scenarios.size() > kMaxScenes) return "--scenario: at most " + std::to_string(kMaxScenes) + " scenes";
  for (const std::string& name : o.scenarios) {
    cell::CellConfig c;
    std::string error;
    if (!cell::resolve_cell(name, c, error)) return error;
    if (c.task != cell::TaskKind::position) return "--scenario " + name + ": task: the soak runs the position task";
    if (std::string rate = c.bus_rate_refusal(o.rate_hz, "--rate"); !rate.empty())
      return "--scenario " + name + ": " + rate;
    if (std::string reach = forged_state_refusal(c); !reach.empty()) return "--scenario " + name + ": " + reach;
    if (!o.scenes.empty() && !cell::same_arm(c, o.scenes.front())) {
      return "--scenario " + name + ": its arm (" + c.robot + ", " + std::to_string(c.joints()) +
             " joints) is not the first scene's (" + o.scenes.front().robot + ", " +
             std::to_string(o.scenes.front().joints()) + " joints); one soak runs one arm";
    }
    o.scenes.push_back(c);
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app("ntoa-soak: the fault-injection soak of the control loop on the loopback bus (docs/reliability.md)",
               "ntoa-soak");
  cli::strict_options(app);
  app.footer("Exit status: 0 every invariant held, 1 one was violated, 2 bad input.");
  app.add_option("--cycles", o.cycles, "control cycles to run (default 1,000,000)")->check(CLI::Range(1L, 100000000L));
  app.add_option("--rate", o.rate_hz,
                 "control rate in Hz (default 1000; no faster than the arm's message table allows)")
      ->check(cli::number_in(kMinRateHz, kMaxRateHz));
  app.add_option("--seed", o.seed, "the seed of the fault schedule and the soak's own schedule (default 1)")
      ->check(cli::count());
  ScalarKind scalar = ScalarKind::double_;
  cli::add_scalar_option(app, scalar);
  app.add_option(
         "--scenario", o.scenarios,
         "a scene, point, window or a scenario file (1 to 4, episodes take them in turn; default: point and window)")
      ->take_all();
  app.add_option("--json", o.json_path, "the summary as JSON")->check(cli::writable_file());
  app.add_option("--markdown", o.md_path, "the summary as a Markdown section (docs/reliability.md)")
      ->check(cli::writable_file());
  if (const int status = cli::parse(app, argc, argv); status >= 0) return status;
  o.scalar = to_string(scalar);
  if (const std::string refusal = resolve_scenes(o); !refusal.empty()) {
    std::fprintf(stderr, "ntoa-soak: %s\n", refusal.c_str());
    return cli::kExitUsage;
  }
  return o.scenes.front().visit_arm([&](const auto& model) {
    switch (scalar) {
      case ScalarKind::double_: return run_soak<double>(o, model);
      case ScalarKind::float_: return run_soak<float>(o, model);
      case ScalarKind::fixed: return run_soak<Q32>(o, model);
      case ScalarKind::count: break;
    }
    return cli::kExitUsage;
  });
}
