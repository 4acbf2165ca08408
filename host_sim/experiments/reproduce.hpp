// SPDX-License-Identifier: Apache-2.0
// reproduce.hpp - `ntoa-sim reproduce`: every experiment of the paper's section 4 (and with --extended the
// same comparisons on the Panda's pose task and the UR5e).
#pragma once

#include <string>

namespace ntoa::sim {

// Runs the experiments with a progress line each, writes DIR/reproduce.json, DIR/tables.md, the CSV series
// and PNG figures; returns 0 when every check against the paper's claims passed. `extended` adds the runs
// beyond the paper (other arms, the pose task) with their own checks, which count towards the status too.
int reproduce(const std::string& out_dir, bool extended = false);

}  // namespace ntoa::sim
