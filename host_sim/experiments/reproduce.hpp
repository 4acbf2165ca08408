// reproduce.hpp - `ntoa-sim reproduce`: every experiment of the paper's section 4.
#pragma once

#include <string>

namespace ntoa::sim {

// Runs the experiments with a progress line each, writes DIR/reproduce.json, DIR/reproduction.md, the
// CSV series and PNG figures; returns 0 when every check against the paper's claims passed.
int reproduce(const std::string& out_dir);

}  // namespace ntoa::sim
