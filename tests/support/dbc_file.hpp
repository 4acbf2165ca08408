// SPDX-License-Identifier: Apache-2.0
// dbc_file.hpp - docs/ntoa.dbc as the tests read it (message id -> name, length, signals), and the
// check that a frame a port sends has a legal length and the DBC's length for its id.
#pragma once

#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::test {

struct DbcSignal {
  int start, length;
  bool is_signed;
  double factor, offset;
};
struct DbcMessage {
  std::string name;
  int length;
  std::map<std::string, DbcSignal> signals;
};

inline std::map<int, DbcMessage> read_dbc(const std::string& path) {
  std::ifstream in(path);
  std::map<int, DbcMessage> out;
  const std::regex bo(R"(^BO_ (\d+) (\w+): (\d+) \w+)");
  const std::regex sg(R"(^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\))");
  std::string line;
  int current = -1;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, bo)) {
      current = std::stoi(m[1]);
      out[current] = {m[2], std::stoi(m[3]), {}};
    } else if (current >= 0 && std::regex_search(line, m, sg)) {
      out[current].signals[m[1]] = {std::stoi(m[2]), std::stoi(m[3]), m[4] == "-", std::stod(m[5]), std::stod(m[6])};
    }
  }
  return out;
}

inline std::map<int, DbcMessage> project_dbc() { return read_dbc(NTOA_SOURCE_DIR "/docs/ntoa.dbc"); }

// Empty when the frame is as the DBC says; otherwise what is wrong, for the failure message.
inline std::string frame_length_problem(const std::map<int, DbcMessage>& dbc, const hal::CanFrame& f) {
  const std::string id = std::to_string(f.id);
  if (!hal::is_legal_frame_length(f.length, f.fd))
    return "id " + id + ": " + std::to_string(f.length) + " bytes is not a legal length";
  const auto it = dbc.find(static_cast<int>(f.id));
  if (it == dbc.end()) return "id " + id + " is not in the DBC";
  if (it->second.length != f.length) {
    return "id " + id + " (" + it->second.name + "): " + std::to_string(f.length) + " bytes, the DBC says " +
           std::to_string(it->second.length);
  }
  return "";
}

}  // namespace ntoa::test
