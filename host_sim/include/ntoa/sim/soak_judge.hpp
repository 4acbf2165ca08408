// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/soak_judge.hpp - the fault-injection soak's record and judge (host_sim/soak/soak_main.cpp,
// docs/reliability.md): the tally per fault class, the violations, what the receivers saw of one cycle,
// and the frame-by-frame judgement of that cycle's faults on the cyclic frames.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "ntoa/enum_names.hpp"
#include "ntoa/sim/fault_injector.hpp"
#include "ntoa/sim/receive_tap.hpp"

namespace ntoa::sim {

struct FaultTally {
  long injected = 0, detected = 0, worst_latency = 0;
  long harmless = 0;  // reorders within their cycle: verified to have changed nothing
  long masked = 0;    // a frame fault another fault or a receiver's resynchronisation already hid (counted, not judged)
  std::string detected_as;
};

// The soak's fault classes, in the order its reports list them: the injector's (FaultClass) and the faults
// the soak makes itself (a babbling node, bus-off, a CRC-valid state out of range).
enum class SoakFault : std::uint8_t {
  babbling,
  bus_off,
  corrupt,
  delay,
  drop,
  duplicate,
  out_of_range,
  reorder,
  silence,
  count
};
inline constexpr EnumNames<SoakFault> kSoakFaultNames{
    {"babbling", "bus_off", "corrupt", "delay", "drop", "duplicate", "out_of_range", "reorder", "silence"}};
static_assert(names_complete(kSoakFaultNames), "every SoakFault has a name");
inline const char* to_string(SoakFault f) { return enum_name(f, kSoakFaultNames); }
// The soak's class of an injector's fault class.
SoakFault soak_fault_of(FaultClass c);

// One tally per class, indexed by it (no allocation in the loop, no name typed twice).
class FaultTallies {
 public:
  FaultTally& operator[](SoakFault f) { return tallies_[static_cast<std::size_t>(f)]; }
  const FaultTally& operator[](SoakFault f) const { return tallies_[static_cast<std::size_t>(f)]; }
  FaultTally& operator[](FaultClass c) { return (*this)[soak_fault_of(c)]; }

 private:
  std::array<FaultTally, static_cast<std::size_t>(SoakFault::count)> tallies_{};
};

struct Soak {
  FaultTallies classes;
  long cycles = 0, episodes = 0, stops = 0, recoveries = 0, worst_recovery = 0, violations = 0;
  long unsafe = 0, commands = 0, nonzero_commands = 0, queue_overflows = 0;
  long rss_after_first_kb = 0, rss_end_kb = 0;
  long repeats_after_crafted = 0, repeats_wrapped = 0;  // E2E repeats that were no duplicate (sim::RepeatTally)
  long allocations_in_loop = -1;                        // heap allocations from the end of the first episode to the end
  std::array<char, 256> first_violation{};

  // printf-style; allocates nothing, so a violation inside the loop is not also counted as an allocation.
  void violation(long cycle, const char* format, ...) __attribute__((format(printf, 3, 4)));
};

void detect(FaultTally& c, long latency, long tolerance, long cycle, Soak& s, const char* what);

// What the receivers saw of this cycle, for judging its frame faults one by one.
struct CycleView {
  static constexpr std::size_t kMaxJoints = protocol::kMaxBusJoints;
  int joints = 0;  // the arm's (1 .. kMaxJoints; the judge refuses 0); the arrays' first `joints` entries are used
  std::array<int, kMaxJoints> sample_age{};     // the controller's, after finish_cycle
  std::array<long, kMaxJoints> missed_delta{};  // each drive's commands_missed over the cycle
  std::array<bool, kMaxJoints> drive_operational{};
  std::array<E2eVerdict, kMaxJoints>
      state_verdict{};  // the controller's E2E verdict on each joint's last state this cycle
  std::array<bool, kMaxJoints> drive_resynchronised{};  // the drive refused a frame as out of sequence this cycle
  int out_of_range_joint = -1;                          // 0-based joint of a crafted out-of-range state this cycle
  bool sync_fault_near = false;                         // a SYNC fault this cycle or the last: drives may answer twice
};

// One-to-one detection of the cyclic frames' faults of one cycle (corruption and duplication are also
// counted by their E2E rejects): a joint state lost (dropped, corrupted, delayed) or reordered past the
// controller's read is a missing sample of that joint in this cycle; a SYNC lost or reordered past the
// drives' read leaves every joint without one; a command lost or reordered past the drives' read is a
// missed command at every operational drive. A reorder within its cycle must change nothing.
void judge_frame_faults(const FrameFaults& f, const CycleView& v, long cycle, Soak& s);

}  // namespace ntoa::sim
