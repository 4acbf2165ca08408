// SPDX-License-Identifier: Apache-2.0
// soak_judge.cpp - the soak's violations and detection latencies, and the judgement of one cycle's faults on its
// SYNC, joint states and command: each detected, harmless or masked, or else a violation (soak_judge.hpp).
#include "ntoa/sim/soak_judge.hpp"

#include <cstdarg>
#include <cstdio>

namespace ntoa::sim {

void Soak::violation(long cycle, const char* format, ...) {
  char what[192];
  va_list args;
  va_start(args, format);
  std::vsnprintf(what, sizeof what, format, args);
  va_end(args);
  if (violations < 20) std::fprintf(stderr, "soak: violation at cycle %ld: %s\n", cycle, what);
  if (violations++ == 0) std::snprintf(first_violation.data(), first_violation.size(), "cycle %ld: %s", cycle, what);
}

void detect(FaultTally& c, long latency, long tolerance, long cycle, Soak& s, const char* what) {
  ++c.detected;
  c.worst_latency = latency > c.worst_latency ? latency : c.worst_latency;
  if (latency > tolerance) s.violation(cycle, "%s detected too late", what);
}

SoakFault soak_fault_of(FaultClass c) {
  switch (c) {
    case FaultClass::drop: return SoakFault::drop;
    case FaultClass::corrupt: return SoakFault::corrupt;
    case FaultClass::delay: return SoakFault::delay;
    case FaultClass::duplicate: return SoakFault::duplicate;
    case FaultClass::reorder: return SoakFault::reorder;
    case FaultClass::silence: return SoakFault::silence;
    case FaultClass::count: break;
  }
  return SoakFault::count;
}

namespace {

FaultClass lost_or_late(FaultClass f, bool late) {
  if (f == FaultClass::drop || f == FaultClass::corrupt || f == FaultClass::delay) return f;
  return f == FaultClass::reorder && late ? f : FrameFaults::kNone;
}

}  // namespace

void judge_frame_faults(const FrameFaults& f, const CycleView& v, long cycle, Soak& s) {
  if (v.joints < 1 || v.joints > static_cast<int>(CycleView::kMaxJoints)) {
    s.violation(cycle, "the cycle view has %d joints (1 to %zu)", v.joints, CycleView::kMaxJoints);
    return;
  }
  const auto name = [](FaultClass c) { return to_string(c); };
  // Corruption is counted by its CRC rejects (one to one); here it is only checked, into a scratch tally.
  FaultTally corrupt_checked;
  const auto tally = [&](FaultClass c) -> FaultTally& {
    return c == FaultClass::corrupt ? corrupt_checked : s.classes[c];
  };
  for (FaultClass fc : {FaultClass::drop, FaultClass::delay, FaultClass::reorder}) {
    s.classes[fc].masked += f.on_stale_answers[static_cast<std::size_t>(fc)];
  }
  for (int j = 0; j < v.joints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const FaultClass fault = f.state[jj];
    if (fault == FrameFaults::kNone || fault == FaultClass::duplicate) continue;
    FaultTally& c = tally(fault);
    const bool missing = v.sample_age[jj] > 0;
    if (lost_or_late(fault, f.state_late[jj]) != FrameFaults::kNone) {
      if (missing) detect(c, 0, 0, cycle, s, name(fault));
      if (!missing) s.violation(cycle, "joint state %s not seen as a missing sample", name(fault));
    } else if (!missing) {
      ++c.harmless;
    } else if (v.out_of_range_joint == j || v.sync_fault_near || v.state_verdict[jj] == E2eVerdict::wrong_sequence) {
      // Out of sequence: the first frame after a gap, which the checker refuses as it resynchronises; the
      // order of the cycle's frames cannot cause that (a reorder swaps frames of different ids).
      ++c.masked;
    } else {
      s.violation(cycle, "a joint state reordered within its cycle went missing");
    }
  }
  if (f.sync != FrameFaults::kNone && f.sync != FaultClass::duplicate) {
    FaultTally& c = tally(f.sync);
    bool all_missing = true, drives_answered = true;
    for (int j = 0; j < v.joints; ++j) all_missing = all_missing && v.sample_age[static_cast<std::size_t>(j)] > 0;
    for (int j = 0; j < v.joints; ++j)
      drives_answered =
          drives_answered &&
          (!v.drive_operational[static_cast<std::size_t>(j)] || v.sample_age[static_cast<std::size_t>(j)] == 0 ||
           f.state[static_cast<std::size_t>(j)] != FrameFaults::kNone || v.out_of_range_joint == j);
    if (lost_or_late(f.sync, f.sync_late) != FrameFaults::kNone) {
      if (all_missing) detect(c, 0, 0, cycle, s, name(f.sync));
      if (!all_missing) s.violation(cycle, "SYNC %s but some joint has a sample of this cycle", name(f.sync));
    } else if (drives_answered) {
      ++c.harmless;
    } else {
      ++c.masked;  // a silenced or restarting drive: its silence is judged as its own class
    }
  }
  if (f.command != FrameFaults::kNone && f.command != FaultClass::duplicate) {
    FaultTally& c = tally(f.command);
    bool all_missed = true, none_missed = true, any_operational = false;
    bool misses_resynchronised = true;  // every drive that missed it refused a frame as out of sequence this cycle
    for (int j = 0; j < v.joints; ++j) {
      if (!v.drive_operational[static_cast<std::size_t>(j)]) continue;
      any_operational = true;
      const bool missed = v.missed_delta[static_cast<std::size_t>(j)] > 0;
      misses_resynchronised = misses_resynchronised && (!missed || v.drive_resynchronised[static_cast<std::size_t>(j)]);
      all_missed = all_missed && v.missed_delta[static_cast<std::size_t>(j)] > 0;
      none_missed = none_missed && v.missed_delta[static_cast<std::size_t>(j)] == 0;
    }
    if (!any_operational) {
      ++c.masked;  // no drive follows commands yet (start-up)
    } else if (lost_or_late(f.command, f.command_late) != FrameFaults::kNone) {
      if (all_missed) detect(c, 0, 0, cycle, s, name(f.command));
      if (!all_missed) s.violation(cycle, "command %s not counted as missed by every drive", name(f.command));
    } else if (none_missed) {
      ++c.harmless;
    } else if (f.sync != FrameFaults::kNone || misses_resynchronised) {
      // Drives without this cycle's SYNC (lost, or refused as the first after a gap while their checker
      // resynchronises) cannot match the command to their period.
      ++c.masked;
    } else {
      s.violation(cycle, "a command reordered within its cycle was missed");
    }
  }
}

}  // namespace ntoa::sim
