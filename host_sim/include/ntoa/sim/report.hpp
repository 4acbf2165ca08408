// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/report.hpp - what a run leaves behind: the JSON summary, the CSV time series, and figures
// drawn by the matplotlib scripts beside the executable.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ntoa/sim/simulator.hpp"

namespace ntoa::sim {

nlohmann::json to_json(const RunResult& r);

// p50, p99 and max of a sample (nearest rank); zeros for an empty one.
std::array<double, 3> percentiles(std::vector<double> values);
// The obstacles as lists of edges [[a], [b]] (for the figures).
nlohmann::json obstacles_json(const Scenario& s);

// Columns: t_s, e_x_m, e_y_m, e_z_m, x_m, y_m, z_m, xd_m, yd_m, zd_m, d_m, theta1_rad .. theta7_rad,
// then link1a_x_m .. link4b_z_m: both end points of the 4 link segments.
bool write_csv(const RunResult& r, const std::string& path, std::string& error);

// Runs `python3 <script> args...` where the script sits in the plot/ folder beside this executable.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& error);

}  // namespace ntoa::sim
