// SPDX-License-Identifier: Apache-2.0
// soak_checks.hpp (ntoa-soak internals) - the definitions of SoakRun's checks (soak_run.hpp, which includes
// this file at its end; not to be included alone): every cycle's command, counters and faults judged, and at
// the end every injected fault accounted for, duplicates one by one from the receivers' E2E verdicts.
#pragma once

#include <cmath>

#include "soak/soak_run.hpp"

namespace ntoa::soak {

// The command is finite, within every joint's velocity limit and zero outside OPERATIONAL.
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

template <typename Scalar, int J>
void SoakRun<Scalar, J>::judge_cycle(long cycle, const CycleFaults& f) {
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

template <typename Scalar, int J>
void SoakRun<Scalar, J>::judge_episode_faults(long cycle, const CycleFaults& f) {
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

// The run's totals: every injected fault accounted for, exactly where the receivers count it.
template <typename Scalar, int J>
void SoakRun<Scalar, J>::finish() {
  auto& s = s_;
  auto& rig = rig_;
  const long cycles = o_.cycles;
  s.cycles = cycles;
  s.rss_end_kb = peak_rss_kb();
  if (s.rss_after_first_kb == 0) s.rss_after_first_kb = s.rss_end_kb;
  if (allocations_at_first_episode_ >= 0) s.allocations_in_loop = allocations_so_far() - allocations_at_first_episode_;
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

}  // namespace ntoa::soak
