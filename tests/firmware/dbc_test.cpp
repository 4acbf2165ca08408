// SPDX-License-Identifier: Apache-2.0
// docs/ntoa.dbc against the firmware: every message of the table is in the DBC with its id and length,
// and frames made by the firmware's encoders, decoded with the DBC's start bits, lengths, signs, factors and
// offsets, give the values the firmware's decoders and resolutions give. The same for the DBCs ntoa-dbc
// writes for 6 and 8 joints, and the committed file is what it writes for 7.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

#include "dbc_file.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/sim/dbc_writer.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::protocol;
using ntoa::test::DbcMessage;
using ntoa::test::DbcSignal;
using ntoa::test::read_dbc;

namespace {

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

namespace {

template <int Joints>
void check_every_message_of_the_table(const std::map<int, DbcMessage>& dbc) {
  for (const MessageSpec& m : kMessageTableOf<Joints>) {
    for (int n = 0; n < m.count; ++n) {
      const int id = instance_id(m, n);
      CHECK_TRUE(message_of<Joints>(static_cast<std::uint32_t>(id)) == &m);
      if (!dbc.count(id)) FAIL(("the DBC lacks the id of " + std::string(m.name)).c_str());
      // What leaves a port: the payload, padded to the next legal CAN FD length.
      const int frame = m.format == FrameFormat::fd ? fd_frame_bytes(m.payload_bytes) : m.payload_bytes;
      CHECK_TRUE(ntoa::hal::is_legal_frame_length(frame, m.format == FrameFormat::fd));
      LONGS_EQUAL(frame, dbc.at(id).length);
    }
  }
  std::size_t frames = 0;
  for (const MessageSpec& m : kMessageTableOf<Joints>) frames += m.count;
  LONGS_EQUAL(frames, dbc.size());  // nothing beyond the table
}

template <int Joints>
void check_joint_frames_decode(const std::map<int, DbcMessage>& dbc, std::mt19937_64& rng) {
  for (int j = 1; j <= Joints; ++j) {
    const DbcMessage& msg = dbc.at(kJointStateBase + j);
    const std::string p = "J" + std::to_string(j) + "_";
    E2eProtector tx(static_cast<std::uint16_t>(kJointStateBase + j));
    for (int n = 0; n < 2000; ++n) {
      const auto raw =
          static_cast<std::int64_t>(rng() % (2 * static_cast<std::uint64_t>(kPositionRawMax) + 1)) - kPositionRawMax;
      const JointStateWire s{raw, static_cast<std::int16_t>(rng())};
      std::uint8_t f[kJointStateBytes];
      encode_joint_state(s, f);
      tx.protect(f, sizeof f);
      const JointStateWire d = decode_joint_state(f);
      DOUBLES_EQUAL(std::ldexp(static_cast<double>(d.position_q32), -kPositionFractionBits),
                    physical(msg.signals.at(p + "Position"), f), 1e-15);
      DOUBLES_EQUAL(d.velocity_mradps * kStateVelocityResolution_radps, physical(msg.signals.at(p + "Velocity"), f),
                    1e-12);
      DOUBLES_EQUAL(n % 16, physical(msg.signals.at(p + "Counter"), f), 0.0);
      DOUBLES_EQUAL(f[0], physical(msg.signals.at(p + "Crc"), f), 0.0);
    }
  }
  const DbcMessage& cmd = dbc.at(kJointCommandId);
  for (int n = 0; n < 2000; ++n) {
    JointCommandWireOf<Joints> c{};
    for (int j = 0; j < Joints; ++j) c.velocity_q28[j] = static_cast<std::int32_t>(rng());
    c.controller_state = static_cast<std::uint8_t>(rng() & 15);
    std::uint8_t f[joint_command_bytes(Joints)];
    encode_joint_command(c, f);
    const JointCommandWireOf<Joints> d = decode_joint_command<Joints>(f);
    for (int j = 0; j < Joints; ++j) {
      DOUBLES_EQUAL(std::ldexp(d.velocity_q28[j], -kCommandFractionBits),
                    physical(cmd.signals.at("CMD_Velocity" + std::to_string(j + 1)), f), 1e-15);
    }
    DOUBLES_EQUAL(d.controller_state, physical(cmd.signals.at("CMD_ControllerState"), f), 0.0);
  }
}

// The DBC ntoa-dbc writes for `joints`, read back by the test's own reader.
std::map<int, DbcMessage> written_dbc(int joints) {
  const std::string name = "ntoa_" + std::to_string(::getpid()) + "_" + std::to_string(joints) + "_joints.dbc";
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << ntoa::sim::dbc_text(joints);
  auto dbc = read_dbc(path);
  std::filesystem::remove(path);
  return dbc;
}

}  // namespace

TEST(Dbc, DescribesEveryMessageOfTheTable) { check_every_message_of_the_table<kJoints>(dbc()); }

TEST(Dbc, CommittedFileIsWhatTheWriterWritesForSevenJoints) {
  std::ifstream in(NTOA_SOURCE_DIR "/docs/ntoa.dbc");
  std::stringstream committed;
  committed << in.rdbuf();
  const std::string written = ntoa::sim::dbc_text(kJoints);
  if (committed.str() != written) {
    std::size_t at = 0;
    while (at < written.size() && at < committed.str().size() && written[at] == committed.str()[at]) ++at;
    const std::size_t line_start = written.rfind('\n', at) == std::string::npos ? 0 : written.rfind('\n', at) + 1;
    std::printf("\n  first difference in the line: %s",
                written.substr(line_start, written.find('\n', at) - line_start).c_str());
    FAIL("docs/ntoa.dbc is not `ntoa-dbc --joints 7`: regenerate it");
  }
}

TEST(Dbc, WrittenForSixAndEightJointsDescribesAndDecodesTheirTables) {
  std::mt19937_64 rng(72);
  const auto six = written_dbc(6);
  check_every_message_of_the_table<6>(six);
  check_joint_frames_decode<6>(six, rng);
  const auto eight = written_dbc(8);
  check_every_message_of_the_table<8>(eight);
  check_joint_frames_decode<8>(eight, rng);
  LONGS_EQUAL(48, eight.at(kJointCommandId).length);  // 34 bytes of payload: the next CAN FD length
  LONGS_EQUAL(32, six.at(kJointCommandId).length);
  CHECK_THROWS(std::invalid_argument, ntoa::sim::dbc_text(kMaxBusJoints + 1));
}

TEST(Dbc, DecodesWhatTheFirmwareEncodes) {
  std::mt19937_64 rng(71);
  check_joint_frames_decode<kJoints>(dbc(), rng);
  const DbcMessage& cs = dbc().at(kControllerStateId);
  for (int n = 0; n < 500; ++n) {
    const ControllerStateWire w{static_cast<std::uint8_t>(rng() % 5), static_cast<std::uint8_t>(rng() % 6),
                                static_cast<std::uint8_t>(rng()), static_cast<std::uint16_t>(rng()),
                                static_cast<std::uint16_t>(rng())};
    std::uint8_t f[kControllerStateBytes];
    encode_controller_state(w, f);
    const ControllerStateWire d = decode_controller_state(f);
    DOUBLES_EQUAL(d.state, physical(cs.signals.at("CS_State"), f), 0.0);
    DOUBLES_EQUAL(d.fault, physical(cs.signals.at("CS_Fault"), f), 0.0);
    DOUBLES_EQUAL(d.step_status, physical(cs.signals.at("CS_StepStatus"), f), 0.0);
    DOUBLES_EQUAL(d.rejected_frames, physical(cs.signals.at("CS_RejectedFrames"), f), 0.0);
    DOUBLES_EQUAL(d.overruns, physical(cs.signals.at("CS_Overruns"), f), 0.0);
  }
  std::uint8_t e[kEmergencyBytes];
  encode_emergency(kEmcyHeartbeat, 1, 3, e);
  const DbcMessage& emcy = dbc().at(kEmergencyBase + kControllerNode);
  DOUBLES_EQUAL(kEmcyHeartbeat, physical(emcy.signals.at("EMCYC_ErrorCode"), e), 0.0);
  DOUBLES_EQUAL(3, physical(emcy.signals.at("EMCYC_Joint"), e), 0.0);
  std::uint8_t s[kSyncBytes];
  encode_sync(201, s);
  DOUBLES_EQUAL(201, physical(dbc().at(kSyncId).signals.at("SYNC_Cycle"), s), 0.0);
}
