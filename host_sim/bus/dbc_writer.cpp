// SPDX-License-Identifier: Apache-2.0
// dbc_writer.cpp - the DBC text of a J-joint arm's message table (dbc_writer.hpp): each frame's id, length, sender,
// receivers and signals (start bit, length, sign, resolution, range), the E2E headers, the CAN FD frame formats.
#include "ntoa/sim/dbc_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ntoa/app/control_loop.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/cell_messages.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::sim {

namespace {

using protocol::MessageSpec;

struct Signal {
  std::string name;
  int start, length;
  bool is_signed;
  std::string factor;  // as printed
  double min, max;
  const char* unit;
};

// Shortest text that reads back as v (the DBC's ranges and plain factors).
std::string plain(double v) {
  char b[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

// A binary resolution 2^-bits, in 17 significant digits with a three-digit exponent.
std::string binary_resolution(int bits) {
  char b[40];
  std::snprintf(b, sizeof b, "%.16E", std::ldexp(1.0, -bits));
  std::string s = b;
  const std::size_t e = s.find('E');
  std::string exponent = s.substr(e + 2);
  while (exponent.size() < 3) exponent = "0" + exponent;
  return s.substr(0, e + 2) + exponent;
}

Signal unsigned_field(const std::string& name, int start, int length, double max) {
  return {name, start, length, false, "1", 0, max, ""};
}

Signal crc(const std::string& prefix) { return unsigned_field(prefix + "Crc", 0, 8, 255); }
Signal counter(const std::string& prefix) { return unsigned_field(prefix + "Counter", 8, 4, 15); }
// The CRC-16 profile's header (e2e_long.hpp): the CRC in bytes 0..1, the counter in byte 2.
std::vector<Signal> long_header(const std::string& prefix) {
  return {unsigned_field(prefix + "Crc", 0, 16, 65535), unsigned_field(prefix + "Counter", 16, 8, 255)};
}
// An int32 at 2^-bits from bit `start`.
Signal fixed_field(const std::string& name, int start, int bits, const char* unit) {
  const double max = std::ldexp(1.0, 31 - bits);
  return {name, start, 32, true, binary_resolution(bits), -max, max, unit};
}
void add_vector(std::vector<Signal>& s, const std::string& name, int start, const char* unit,
                int bits = protocol::kCellLengthFractionBits) {
  const char* axes[] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) s.push_back(fixed_field(name + axes[i], start + 32 * i, bits, unit));
}

std::vector<Signal> emergency_signals(const std::string& prefix, int joints) {
  return {unsigned_field(prefix + "_ErrorCode", 0, 16, 65535), unsigned_field(prefix + "_ErrorRegister", 16, 8, 255),
          unsigned_field(prefix + "_Reason", 24, 8, 255), unsigned_field(prefix + "_Joint", 32, 8, joints)};
}

std::vector<Signal> joint_state_signals(int joint) {
  const std::string p = "J" + std::to_string(joint) + "_";
  const double position_max = std::ldexp(1.0, protocol::kPositionBits - 1 - protocol::kPositionFractionBits);
  return {
      crc(p),
      counter(p),
      {p + "Position", 12, protocol::kPositionBits, true, binary_resolution(protocol::kPositionFractionBits),
       -position_max, position_max, "rad"},
      {p + "Velocity", 48, 16, true, plain(protocol::kStateVelocityResolution_radps),
       -32768 * protocol::kStateVelocityResolution_radps, 32767 * protocol::kStateVelocityResolution_radps, "rad/s"}};
}

std::vector<Signal> joint_command_signals(int joints) {
  std::vector<Signal> s = long_header("CMD_");
  s.push_back(unsigned_field("CMD_ControllerState", 24, 8, 255));
  for (int j = 0; j < joints; ++j)
    s.push_back(
        fixed_field("CMD_Velocity" + std::to_string(j + 1), 32 + 32 * j, protocol::kCommandFractionBits, "rad/s"));
  return s;
}

std::vector<Signal> task_setpoint_signals() {
  std::vector<Signal> s = long_header("SP_");
  s.push_back(unsigned_field("SP_SyncCycle", 24, 8, 255));
  s.push_back(unsigned_field("SP_Sequence", 32, 16, 65535));
  s.push_back({"SP_Lead", 48, 16, false, "1", 0, 65535, "us"});
  add_vector(s, "SP_Position", 64, "m");
  add_vector(s, "SP_Velocity", 160, "m/s");
  const char* q[] = {"W", "X", "Y", "Z"};
  for (int i = 0; i < 4; ++i)
    s.push_back(fixed_field(std::string("SP_Quaternion") + q[i], 256 + 32 * i, protocol::kQuaternionFractionBits, ""));
  add_vector(s, "SP_AngularVelocity", 384, "rad/s");
  return s;
}

std::vector<Signal> obstacle_update_signals() {
  std::vector<Signal> s = long_header("OB_");
  s.push_back(unsigned_field("OB_SyncCycle", 24, 8, 255));
  s.push_back(unsigned_field("OB_Slot", 32, 8, 255));
  s.push_back(unsigned_field("OB_Shape", 40, 8, 4));
  s.push_back({"OB_Offset", 48, 16, true, "1", -32768, 32767, "us"});
  add_vector(s, "OB_A", 64, "m");
  add_vector(s, "OB_B", 160, "m");
  s.push_back(fixed_field("OB_Radius", 256, protocol::kCellLengthFractionBits, "m"));
  add_vector(s, "OB_Velocity", 288, "m/s");
  return s;
}

std::vector<Signal> controller_state_signals() {
  const auto last = [](std::size_t names) { return static_cast<double>(names - 1); };
  return {crc("CS_"),
          counter("CS_"),
          unsigned_field("CS_State", 12, 4, last(app::kLoopStateNames.size())),
          unsigned_field("CS_Fault", 16, 8, last(app::kFaultReasonNames.size())),
          unsigned_field("CS_StepStatus", 24, 8, 255),
          unsigned_field("CS_RejectedFrames", 32, 16, 65535),
          unsigned_field("CS_Overruns", 48, 16, 65535)};
}

struct Frame {
  int id;
  std::string name;
  int length;
  std::string sender;
  std::string receivers;
  std::vector<Signal> signals;
  bool fd;
};

std::string drives(int joints) {
  std::string s;
  for (int j = 1; j <= joints; ++j) s += (j > 1 ? "," : "") + std::string("DRIVE") + std::to_string(j);
  return s;
}

// The n-th frame of message m: its DBC name, sender, receivers and signals.
Frame frame_of(const MessageSpec& m, int n, int joints) {
  const std::string name = m.name;
  // One frame per drive (and, for some, the controller's own last), or one frame from the controller.
  const bool per_node = name == "JOINT_STATE" || m.controller_too;
  const bool controller = !per_node || (m.controller_too && n == m.count - 1);
  const std::string node = controller ? "CONTROLLER" : "DRIVE" + std::to_string(n + 1);
  const std::string suffix = !per_node ? "" : (controller ? "_CONTROLLER" : "_" + std::to_string(n + 1));
  const int length =
      m.format == protocol::FrameFormat::fd ? protocol::fd_frame_bytes(m.payload_bytes) : m.payload_bytes;
  Frame f{
      protocol::instance_id(m, n),          name + suffix, length, node, controller ? drives(joints) : "CONTROLLER", {},
      m.format == protocol::FrameFormat::fd};
  if (name == "TASK_SETPOINT" || name == "OBSTACLE_UPDATE") {  // the cell's inputs, to the controller alone
    f.sender = name == "TASK_SETPOINT" ? "PLANNER" : "PERCEPTION";
    f.receivers = "CONTROLLER";
    f.signals = name == "TASK_SETPOINT" ? task_setpoint_signals() : obstacle_update_signals();
  }
  const std::string tag = controller ? "C" : std::to_string(n + 1);
  if (name == "NMT") f.signals = {unsigned_field("NMT_Command", 0, 8, 255), unsigned_field("NMT_Node", 8, 8, 127)};
  if (name == "SYNC") f.signals = {crc("SYNC_"), counter("SYNC_"), unsigned_field("SYNC_Cycle", 16, 8, 255)};
  if (name == "EMCY") f.signals = emergency_signals("EMCY" + tag, joints);
  if (name == "JOINT_STATE") f.signals = joint_state_signals(n + 1);
  if (name == "CONTROLLER_STATE") f.signals = controller_state_signals();
  if (name == "JOINT_COMMAND") f.signals = joint_command_signals(joints);
  if (name == "HEARTBEAT") f.signals = {unsigned_field("HB" + tag + "_State", 0, 8, 127)};
  if (f.signals.empty()) throw std::logic_error("dbc_text: no signal layout for " + name);
  return f;
}

template <int Joints>
std::map<int, Frame> frames_of() {
  std::map<int, Frame> frames;
  for (const MessageSpec& m : protocol::kMessageTableOf<Joints>) {
    for (int n = 0; n < m.count; ++n) frames.emplace(protocol::instance_id(m, n), frame_of(m, n, Joints));
  }
  return frames;
}

template <int Joints>
std::string rate_text() {
  constexpr std::uint32_t min_period = protocol::min_period_us<Joints>(protocol::BusTiming{});
  if (min_period <= 1000) return "1 kHz";
  return "at most " + std::to_string(1000000 / min_period) + " Hz (a period of " + std::to_string(min_period) +
         " us or more keeps the bus within 60 %)";
}

template <int Joints>
std::string dbc_of() {
  std::string out = "VERSION \"ntoa 0.2\"\n\nNS_ :\n\nBS_:\n\nBU_: CONTROLLER";
  for (int j = 1; j <= Joints; ++j) out += " DRIVE" + std::to_string(j);
  out += " PLANNER PERCEPTION\n\n";
  const std::map<int, Frame> frames = frames_of<Joints>();
  for (const auto& [id, f] : frames) {
    out += "BO_ " + std::to_string(id) + " " + f.name + ": " + std::to_string(f.length) + " " + f.sender + "\n";
    for (const Signal& s : f.signals) {
      out += " SG_ " + s.name + " : " + std::to_string(s.start) + "|" + std::to_string(s.length) + "@1" +
             (s.is_signed ? "-" : "+") + " (" + s.factor + ",0) [" + plain(s.min) + "|" + plain(s.max) + "] \"" +
             s.unit + "\" " + f.receivers + "\n";
    }
    out += "\n";
  }
  out += "CM_ \"ntoa CAN FD protocol: 1 Mbit/s arbitration, 5 Mbit/s data, " + rate_text<Joints>() +
         ". See docs/protocol.md. Byte 0 of the E2E-protected messages of up to 8 bytes is CRC-8 SAE J1850 over the "
         "CAN id "
         "and bytes 1..n-1, the low nibble of byte 1 their alive counter; the longer ones carry CRC-16/CCITT-FALSE in "
         "bytes "
         "0..1 over bytes 2..n-1 and the CAN id, and their counter in byte 2.\";\n";
  out += "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\"";
  for (int i = 0; i < 12; ++i) out += ",\"reserved\"";
  out += ",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\nBA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n";
  for (const auto& [id, f] : frames) {
    if (f.fd) out += "BA_ \"VFrameFormat\" BO_ " + std::to_string(id) + " 14;\n";
  }
  return out;
}

template <int... Joints>
std::string dispatch(int joints, std::integer_sequence<int, Joints...>) {
  std::string out;
  const bool found = ((joints == Joints + 1 ? (out = dbc_of<Joints + 1>(), true) : false) || ...);
  if (!found) {
    throw std::invalid_argument("joints: " + std::to_string(joints) + " is not in [1, " +
                                std::to_string(protocol::kMaxBusJoints) + "]");
  }
  return out;
}

}  // namespace

std::string dbc_text(int joints) {
  return dispatch(joints, std::make_integer_sequence<int, protocol::kMaxBusJoints>{});
}

}  // namespace ntoa::sim
