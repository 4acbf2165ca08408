// SPDX-License-Identifier: Apache-2.0
// soak_report.hpp (ntoa-soak internals) - the soak's summary: the table of fault classes (injected, detected,
// harmless, hidden, latency, how detected) and the run's totals on stdout, as JSON (--json) and as the
// Markdown section docs/reliability.md holds (--markdown).
#pragma once

#include "ntoa/sim/soak_judge.hpp"
#include "soak/soak_options.hpp"

namespace ntoa::soak {

// Writes the summaries; returns the soak's exit status: 0 when no invariant was violated and no command was
// unsafe, else 1.
int write_reports(const sim::Soak& s, const Options& o);

}  // namespace ntoa::soak
