// SPDX-License-Identifier: Apache-2.0
// soak_report.cpp - the soak's summary on stdout, as JSON and as Markdown (soak_report.hpp).
#include "soak/soak_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace ntoa::soak {

using sim::FaultTally;
using sim::Soak;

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

}  // namespace ntoa::soak
