// docs/ntoa.dbc against the firmware: every cyclic message of the table is in the DBC with its id and
// length, and frames made by the firmware's encoders, decoded with the DBC's start bits, lengths, signs,
// factors and offsets, give the values the firmware's decoders and resolutions give.
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::protocol;

namespace {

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

std::map<int, DbcMessage> read_dbc(const std::string& path) {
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

// Little-endian (Intel, @1) extraction as a DBC tool does it.
double physical(const DbcSignal& s, const std::uint8_t* frame) {
  std::uint64_t raw = 0;
  for (int i = 0; i < s.length; ++i) {
    const int bit = s.start + i;
    raw |= static_cast<std::uint64_t>((frame[bit / 8] >> (bit % 8)) & 1u) << i;
  }
  double value = static_cast<double>(raw);
  if (s.is_signed && ((raw >> (s.length - 1)) & 1u)) value -= std::ldexp(1.0, s.length);
  return value * s.factor + s.offset;
}

}  // namespace

// Read per test (not cached in a static) so CppUTest's leak check sees every allocation freed.
TEST_GROUP(Dbc) {
  std::map<int, DbcMessage> messages;
  void setup() override { messages = read_dbc(NTOA_SOURCE_DIR "/docs/ntoa.dbc"); }
  const std::map<int, DbcMessage>& dbc() const { return messages; }
};

TEST(Dbc, DescribesEveryCyclicMessage) {
  CHECK(dbc().size() >= 9);
  LONGS_EQUAL(static_cast<long>(kSyncBytes), dbc().at(kSyncId).length);
  for (int j = 1; j <= kJoints; ++j) LONGS_EQUAL(static_cast<long>(kJointStateBytes), dbc().at(kJointStateBase + j).length);
  LONGS_EQUAL(32, dbc().at(kJointCommandId).length);  // 30 bytes in a DLC-32 FD frame
}

TEST(Dbc, DecodesWhatTheFirmwareEncodes) {
  std::mt19937 rng(71);
  for (int j = 1; j <= kJoints; ++j) {
    const DbcMessage& msg = dbc().at(kJointStateBase + j);
    const std::string p = "J" + std::to_string(j) + "_";
    E2eProtector tx(static_cast<std::uint16_t>(kJointStateBase + j));
    for (int n = 0; n < 2000; ++n) {
      const JointStateWire s{static_cast<std::int32_t>(rng()), static_cast<std::int16_t>(rng()), static_cast<std::uint8_t>(rng() & 15)};
      std::uint8_t f[kJointStateBytes];
      encode_joint_state(s, f);
      tx.protect(f, sizeof f);
      const JointStateWire d = decode_joint_state(f);
      DOUBLES_EQUAL(d.position_urad * kPositionResolution_rad, physical(msg.signals.at(p + "Position"), f), 1e-12);
      DOUBLES_EQUAL(d.velocity_mradps * kStateVelocityResolution_radps, physical(msg.signals.at(p + "Velocity"), f), 1e-12);
      DOUBLES_EQUAL(d.drive_status, physical(msg.signals.at(p + "DriveStatus"), f), 0.0);
      DOUBLES_EQUAL(n % 16, physical(msg.signals.at(p + "Counter"), f), 0.0);
      DOUBLES_EQUAL(f[0], physical(msg.signals.at(p + "Crc"), f), 0.0);
    }
  }
  const DbcMessage& cmd = dbc().at(kJointCommandId);
  for (int n = 0; n < 2000; ++n) {
    JointCommandWire c{};
    for (int j = 0; j < kJoints; ++j) c.velocity_uradps[j] = static_cast<std::int32_t>(rng());
    c.controller_state = static_cast<std::uint8_t>(rng() & 15);
    std::uint8_t f[kJointCommandBytes];
    encode_joint_command(c, f);
    const JointCommandWire d = decode_joint_command(f);
    for (int j = 0; j < kJoints; ++j) {
      DOUBLES_EQUAL(d.velocity_uradps[j] * kCommandResolution_radps,
                    physical(cmd.signals.at("CMD_Velocity" + std::to_string(j + 1)), f), 1e-12);
    }
    DOUBLES_EQUAL(d.controller_state, physical(cmd.signals.at("CMD_ControllerState"), f), 0.0);
  }
  std::uint8_t s[kSyncBytes];
  encode_sync(201, s);
  DOUBLES_EQUAL(201, physical(dbc().at(kSyncId).signals.at("SYNC_Cycle"), s), 0.0);
}
