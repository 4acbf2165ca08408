// SPDX-License-Identifier: Apache-2.0
// ntoa-candecode: the project's decoder for `candump -L` logs, and a frame crafter for `cansend`.
//   ntoa-candecode log FILE [--json OUT]   decodes every frame with the firmware's codecs, checks each frame's
//                                          length against the message table, E2E per id, the SYNC sequence
//   ntoa-candecode state JOINT POSITION_RAD COUNTER [--bad-crc]   prints a JOINT_STATE frame in cansend syntax
// Exit: 0 ok, 1 the log has wrong lengths, E2E errors, a broken SYNC sequence or commands outside OPERATIONAL,
// 2 bad input (a line that is not a candump -L frame is bad input: a binary file is not a log).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ntoa/cli/cli_support.hpp"
#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"

namespace {

using namespace ntoa::protocol;

int usage_error(const std::string& m) { return ntoa::cli::usage_error("ntoa-candecode", m); }

std::string message_name(std::uint32_t id) {
  const MessageSpec* m = message_of(id);
  return m == nullptr ? "UNKNOWN" : m->name;
}

// The frame length the message table gives `id` (its payload in the next legal length), or -1.
int expected_length(std::uint32_t id) {
  const MessageSpec* m = message_of(id);
  if (m == nullptr) return -1;
  return m->format == FrameFormat::fd ? ntoa::hal::fd_frame_bytes(m->payload_bytes) : m->payload_bytes;
}

bool is_hex(const std::string& s) { return s.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos; }

// "(1700000000.123456) vcan0 181##1AABB..." or "... 700#05"; false for anything else.
bool parse_line(const std::string& line, std::uint32_t& id, std::vector<std::uint8_t>& data, bool& fd) {
  std::istringstream in(line);
  std::string ts, iface, frame, rest;
  if (!(in >> ts >> iface >> frame) || (in >> rest) || ts.size() < 3 || ts.front() != '(' || ts.back() != ')')
    return false;
  const std::size_t hash = frame.find('#');
  if (hash == 0 || hash == std::string::npos || hash > 3 || !is_hex(frame.substr(0, hash))) return false;
  id = static_cast<std::uint32_t>(std::strtoul(frame.substr(0, hash).c_str(), nullptr, 16));
  fd = hash + 1 < frame.size() && frame[hash + 1] == '#';
  if (fd && (hash + 2 >= frame.size() || !is_hex(frame.substr(hash + 2, 1)))) return false;  // "##<flags nibble><data>"
  const std::string hex = frame.substr(hash + (fd ? 3 : 1));
  if (!is_hex(hex) || hex.size() % 2 != 0 || hex.size() / 2 > (fd ? 64u : 8u) || id > 0x7FF) return false;
  data.clear();
  for (std::size_t i = 0; i < hex.size(); i += 2)
    data.push_back(static_cast<std::uint8_t>(std::strtoul(hex.substr(i, 2).c_str(), nullptr, 16)));
  return true;
}

int decode_log(const std::string& path, const std::string& json_out) {
  std::ifstream in(path);
  if (!in) return usage_error("cannot open log '" + path + "'");
  std::map<std::string, long> counts;
  std::map<std::uint32_t, E2eChecker> checkers;
  std::map<std::uint32_t, E2eLongChecker> long_checkers;
  std::map<std::string, long> e2e;
  std::map<std::string, long> wrong_length;
  long lines = 0, sync_gaps = 0, commands_nonzero_outside_operational = 0, line_number = 0;
  int last_cycle = -1;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    std::uint32_t id = 0;
    std::vector<std::uint8_t> d;
    bool fd = false;
    if (line.empty()) continue;
    if (!parse_line(line, id, d, fd))
      return usage_error(path + ": line " + std::to_string(line_number) + " is not a candump -L frame");
    ++lines;
    const std::string name = message_name(id);
    ++counts[name];
    const int length = static_cast<int>(d.size());
    if (!ntoa::hal::is_legal_frame_length(length, fd) || (expected_length(id) >= 0 && length != expected_length(id)))
      ++wrong_length[name];
    if (const MessageSpec* spec = message_of(id); spec != nullptr && spec->e2e != E2eProfile::none) {
      // E2E protects the payload, not the zero padding up to a legal CAN FD length (34 of an 8-joint command's 48).
      const std::size_t payload = std::min<std::size_t>(d.size(), spec->payload_bytes);
      const auto data_id = static_cast<std::uint16_t>(id);
      ++e2e[to_string(spec->e2e == E2eProfile::crc8
                          ? checkers.try_emplace(id, data_id, 2).first->second.check(d.data(), payload)
                          : long_checkers.try_emplace(id, data_id, 2).first->second.check(d.data(), payload))];
    }
    if (name == "SYNC" && d.size() == kSyncBytes) {
      if (last_cycle >= 0 && d[2] != ((last_cycle + 1) & 0xFF)) ++sync_gaps;
      last_cycle = d[2];
    }
    if (name == "JOINT_COMMAND" && d.size() == kJointCommandFrameBytes) {
      std::uint8_t p[kJointCommandBytes];
      for (std::size_t i = 0; i < kJointCommandBytes; ++i) p[i] = d[i];
      const JointCommandWire c = decode_joint_command(p);
      bool nonzero = false;
      for (int j = 0; j < kJoints; ++j) nonzero = nonzero || c.velocity_q28[j] != 0;
      if (nonzero && c.controller_state != 2) ++commands_nonzero_outside_operational;
    }
  }
  const long e2e_errors = lines == 0 ? 0 : [&] {
    long n = 0;
    for (const auto& [k, v] : e2e) n += (k == "ok" || k == "ok_some_lost") ? 0 : v;
    return n;
  }();
  long wrong_lengths = 0;
  for (const auto& [k, v] : wrong_length) wrong_lengths += v;
  nlohmann::json j = {{"frames", lines},
                      {"messages", counts},
                      {"wrong_length", wrong_length},
                      {"wrong_lengths", wrong_lengths},
                      {"e2e", e2e},
                      {"e2e_errors", e2e_errors},
                      {"sync_gaps", sync_gaps},
                      {"nonzero_commands_outside_operational", commands_nonzero_outside_operational}};
  std::printf("%s\n", j.dump().c_str());
  if (!json_out.empty() && !(std::ofstream(json_out) << j.dump(2) << "\n"))
    return usage_error("--json: cannot write '" + json_out + "'");
  const bool clean =
      wrong_lengths == 0 && e2e_errors == 0 && sync_gaps == 0 && commands_nonzero_outside_operational == 0;
  return clean ? ntoa::cli::kExitOk : ntoa::cli::kExitOutcome;
}

int craft_state(int joint, double position, int counter, bool bad_crc) {
  std::uint8_t p[kJointStateBytes];
  encode_joint_state({static_cast<std::int64_t>(std::llround(std::ldexp(position, kPositionFractionBits))), 0}, p);
  p[1] = static_cast<std::uint8_t>((p[1] & 0xF0u) | static_cast<std::uint8_t>(counter));
  const auto id = static_cast<std::uint16_t>(kJointStateBase + joint);
  p[0] = e2e_crc(id, p, sizeof p);
  if (bad_crc) p[0] = static_cast<std::uint8_t>(p[0] ^ 0x5A);
  std::printf("%03X##1", id);  // FD frame with bit-rate switch, as the drives send it
  for (std::uint8_t b : p) std::printf("%02X", b);
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("ntoa-candecode: decodes candump -L logs of the ntoa protocol, crafts frames for cansend",
               "ntoa-candecode");
  ntoa::cli::strict_options(app);
  app.require_subcommand(1, 1);
  app.footer("Exit status: 0 ok, 1 the log breaks the protocol, 2 bad input.");
  std::string log_path, json_out;
  CLI::App* log =
      app.add_subcommand("log", "decode a candump -L log: lengths, E2E, SYNC sequence, commands (JSON on stdout)");
  log->add_option("FILE", log_path, "the candump -L log")->required()->check(CLI::ExistingFile);
  log->add_option("--json", json_out, "also write the summary, indented, to this file")
      ->check(ntoa::cli::writable_file());
  int joint = 1, counter = 0;
  double position = 0;
  bool bad_crc = false;
  CLI::App* state = app.add_subcommand("state", "print a JOINT_STATE frame in cansend syntax");
  state->add_option("JOINT", joint, "the joint, 1..7")->required()->check(CLI::Range(1, kJoints));
  state->add_option("POSITION_RAD", position, "the position in rad, within +-8")
      ->required()
      ->check(ntoa::cli::number_in(-8.0, 8.0));
  state->add_option("COUNTER", counter, "the E2E alive counter, 0..15")->required()->check(CLI::Range(0, 15));
  state->add_flag("--bad-crc", bad_crc, "spoil the CRC (a frame the controller must reject)");
  if (const int status = ntoa::cli::parse(app, argc, argv); status >= 0) return status;
  if (*log) return decode_log(log_path, json_out);
  return craft_state(joint, position, counter, bad_crc);
}
