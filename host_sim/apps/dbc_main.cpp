// SPDX-License-Identifier: Apache-2.0
// ntoa-dbc: the DBC file of the message table for an arm of J joints (host_sim/bus/dbc_writer.hpp).
//   ntoa-dbc [--joints J] [--out FILE|-]
// docs/ntoa.dbc is `ntoa-dbc --joints 7`. Exit: 0 written, 2 bad input (one line naming the option).
#include <cstdio>
#include <fstream>
#include <string>

#include "ntoa/sim/dbc_writer.hpp"
#include "ntoa/cli/cli_support.hpp"
#include "ntoa/protocol/messages.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ntoa-dbc: the CAN message table of an arm of J joints as a DBC file", "ntoa-dbc"};
  ntoa::cli::strict_options(app);
  int joints = ntoa::protocol::kJoints;
  std::string out = "-";
  app.add_option("--joints", joints, "the arm's joint count (drives are CAN nodes 1 .. J; default 7)")
      ->check(CLI::Range(1, ntoa::protocol::kMaxBusJoints));
  app.add_option("--out", out, "where to write the DBC (default -: stdout)")->check(ntoa::cli::writable_file(true));
  if (const int rc = ntoa::cli::parse(app, argc, argv); rc >= 0) return rc;
  const std::string text = ntoa::sim::dbc_text(joints);
  if (out == "-") {
    std::fputs(text.c_str(), stdout);
    return ntoa::cli::kExitOk;
  }
  std::ofstream file(out);
  file << text;
  if (!file) return ntoa::cli::usage_error("ntoa-dbc", "--out: cannot write '" + out + "'");
  return ntoa::cli::kExitOk;
}
