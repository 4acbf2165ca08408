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
//
// The soak's parts: its options and scenes (soak_options.hpp), the faults it makes itself (soak_faults.hpp),
// the rig of loop, drives and taps (soak_rig.hpp), the run (soak_run.hpp) and its checks (soak_checks.hpp),
// the reports (soak_report.hpp).
#include "ntoa/cli/cli_support.hpp"
#include "soak/soak_options.hpp"
#include "soak/soak_run.hpp"

int main(int argc, char** argv) {
  using namespace ntoa;
  soak::Options o;
  if (const int status = soak::parse_options(argc, argv, o); status != soak::kRunSoak) return status;
  if (const cell::MaybeRefusal refusal = soak::resolve_scenes(o))
    return cli::usage_error("ntoa-soak", refusal->message());
  return o.scenes.front().visit_arm([&](const auto& model) {
    switch (o.scalar_kind) {
      case ScalarKind::double_: return soak::run_soak<double>(o, model);
      case ScalarKind::float_: return soak::run_soak<float>(o, model);
      case ScalarKind::fixed: return soak::run_soak<Q32>(o, model);
      case ScalarKind::count: break;
    }
    return cli::kExitUsage;
  });
}
