// SPDX-License-Identifier: Apache-2.0
// reproduction.hpp (ntoa-sim internals) - what `ntoa-sim reproduce` accumulates (the runs, their JSON, the
// Markdown tables, the checks against the paper's claims and the extended ones) and the sections that add
// to it, in the order reproduce.cpp calls them: the paper's tables and checks (paper_sections.cpp), the
// extended runs (extended_section.cpp), the clearance family (clearance_section.cpp) and the cell
// experiments (cell_section.cpp).
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/paper_experiments.hpp"
#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim::reproduction {

struct Check {
  std::string what;
  bool passed;
};

// Everything a reproduction accumulates: the runs, their JSON, the Markdown tables and the checks.
struct Reproduction {
  explicit Reproduction(bool extended) : ex(experiments(extended)) {}
  std::vector<Experiment> ex;
  std::vector<RunResult> runs;
  nlohmann::json json = {{"runs", nlohmann::json::array()}};
  std::ostringstream md;
  std::vector<Check> checks;
  std::vector<Check> extended_checks;                 // not the paper's: its checks stay as they are
  const RunResult* run(const std::string& id) const;  // the run of experiment `id`, or nullptr
};

// printf-style formatting of one number into a string (format checked by the compiler at each call).
__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...);
// A table's three MAV cells, e_X | e_Y | e_Z.
std::string mav_cells(const Vector3<double>& v);

// The paper's sections (paper_sections.cpp): Table 1, Table 2, Theorem 4, the distance checks, the table of
// all runs, and the rounding experiment (its runs, CSV and figure; false when the figure cannot be drawn).
void table1(Reproduction& rep);
void table2(Reproduction& rep);
void theorem4(Reproduction& rep);
void distance_checks(Reproduction& rep);
void all_runs_table(Reproduction& rep);
bool rounding_section(const std::string& out_dir, Reproduction& rep);

// With --extended (nothing otherwise): the extended runs' table and checks (extended_section.cpp), the
// clearance family (clearance_section.cpp) and the cell experiments (cell_section.cpp); false when a CSV or a
// figure cannot be written.
void extended_section(Reproduction& rep);
bool clearance_section(const std::string& out_dir, Reproduction& rep);
bool cell_section(const std::string& out_dir, Reproduction& rep);

}  // namespace ntoa::sim::reproduction
