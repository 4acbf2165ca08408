// ntoa-candecode: the project's decoder for `candump -L` logs, and a frame crafter for `cansend`.
//   ntoa-candecode log FILE [--json OUT]     decodes every frame with the firmware's codecs, checks E2E per id
//                                            and prints the message sequence summary (counts, SYNC continuity)
//   ntoa-candecode state JOINT POSITION_RAD COUNTER [--bad-crc]   prints a JOINT_STATE frame in cansend syntax
// Exit: 0 ok, 1 the log has E2E errors or a broken SYNC sequence, 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

namespace {

using namespace ntoa::protocol;

int usage_error(const std::string& m) {
  std::fprintf(stderr, "ntoa-candecode: %s\n", m.c_str());
  return 2;
}

std::string message_name(std::uint32_t id) {
  if (id == kSyncId) return "SYNC";
  if (id == kNmtId) return "NMT";
  if (id == kJointCommandId) return "JOINT_COMMAND";
  if (id == kControllerStateId) return "CONTROLLER_STATE";
  if (id > kJointStateBase && id <= kJointStateBase + kJoints) return "JOINT_STATE";
  if (id > kHeartbeatBase && id <= kHeartbeatBase + kControllerNode) return "HEARTBEAT";
  if (id > kEmergencyBase && id <= kEmergencyBase + kControllerNode) return "EMCY";
  return "UNKNOWN";
}

bool is_protected(std::uint32_t id) {
  const std::string n = message_name(id);
  return n == "SYNC" || n == "JOINT_COMMAND" || n == "CONTROLLER_STATE" || n == "JOINT_STATE";
}

// "(1700000000.123456) vcan0 181##1AABB..." or "... 700#05".
bool parse_line(const std::string& line, std::uint32_t& id, std::vector<std::uint8_t>& data, bool& fd) {
  std::istringstream in(line);
  std::string ts, iface, frame;
  if (!(in >> ts >> iface >> frame)) return false;
  const std::size_t hash = frame.find('#');
  if (hash == std::string::npos) return false;
  id = static_cast<std::uint32_t>(std::strtoul(frame.substr(0, hash).c_str(), nullptr, 16));
  fd = hash + 1 < frame.size() && frame[hash + 1] == '#';
  std::string hex = frame.substr(hash + (fd ? 3 : 1));  // FD: "##<flags nibble><data>"
  data.clear();
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) data.push_back(static_cast<std::uint8_t>(std::strtoul(hex.substr(i, 2).c_str(), nullptr, 16)));
  return true;
}

int decode_log(const std::string& path, const std::string& json_out) {
  std::ifstream in(path);
  if (!in) return usage_error("cannot open log '" + path + "'");
  std::map<std::string, long> counts;
  std::map<std::uint32_t, E2eChecker> checkers;
  std::map<std::string, long> e2e;
  long lines = 0, sync_gaps = 0, commands_nonzero_outside_operational = 0;
  int last_cycle = -1;
  std::string line;
  while (std::getline(in, line)) {
    std::uint32_t id = 0;
    std::vector<std::uint8_t> d;
    bool fd = false;
    if (!parse_line(line, id, d, fd)) continue;
    ++lines;
    const std::string name = message_name(id);
    ++counts[name];
    if (is_protected(id)) {
      auto it = checkers.try_emplace(id, static_cast<std::uint16_t>(id), 2).first;
      ++e2e[to_string(it->second.check(d.data(), d.size()))];
    }
    if (name == "SYNC" && d.size() == kSyncBytes) {
      if (last_cycle >= 0 && d[2] != ((last_cycle + 1) & 0xFF)) ++sync_gaps;
      last_cycle = d[2];
    }
    if (name == "JOINT_COMMAND" && d.size() >= kJointCommandBytes) {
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
  nlohmann::json j = {{"frames", lines}, {"messages", counts}, {"e2e", e2e}, {"e2e_errors", e2e_errors}, {"sync_gaps", sync_gaps},
                      {"nonzero_commands_outside_operational", commands_nonzero_outside_operational}};
  std::printf("%s\n", j.dump().c_str());
  if (!json_out.empty()) std::ofstream(json_out) << j.dump(2) << "\n";
  return e2e_errors == 0 && sync_gaps == 0 && commands_nonzero_outside_operational == 0 ? 0 : 1;
}

int craft_state(int argc, char** argv) {
  if (argc < 5) return usage_error("state JOINT POSITION_RAD COUNTER [--bad-crc]");
  const int joint = std::atoi(argv[2]);
  const double position = std::strtod(argv[3], nullptr);
  const int counter = std::atoi(argv[4]);
  if (joint < 1 || joint > kJoints || counter < 0 || counter > 15) return usage_error("JOINT 1..7, COUNTER 0..15");
  std::uint8_t p[kJointStateBytes];
  encode_joint_state({static_cast<std::int64_t>(std::llround(std::ldexp(position, kPositionFractionBits))), 0}, p);
  p[1] = static_cast<std::uint8_t>((p[1] & 0xF0u) | static_cast<std::uint8_t>(counter));
  const auto id = static_cast<std::uint16_t>(kJointStateBase + joint);
  p[0] = e2e_crc(id, p, sizeof p);
  if (argc > 5 && std::string(argv[5]) == "--bad-crc") p[0] = static_cast<std::uint8_t>(p[0] ^ 0x5A);
  std::printf("%03X##1", id);  // FD frame with bit-rate switch, as the drives send it
  for (std::uint8_t b : p) std::printf("%02X", b);
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "log") {
    std::string out;
    if (argc == 5 && std::string(argv[3]) == "--json") out = argv[4];
    return decode_log(argv[2], out);
  }
  if (argc >= 2 && std::string(argv[1]) == "state") return craft_state(argc, argv);
  return usage_error("usage: ntoa-candecode log FILE [--json OUT] | state JOINT POSITION_RAD COUNTER [--bad-crc]");
}
