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

#include "dbc_file.hpp"
#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"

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

TEST(Dbc, DescribesEveryMessageOfTheTable) {
  for (const MessageSpec& m : kMessageTable) {
    for (int n = 0; n < m.count; ++n) {
      const int id = instance_id(m, n);
      CHECK_TRUE(message_of(static_cast<std::uint32_t>(id)) == &m);
      if (!dbc().count(id)) FAIL(("docs/ntoa.dbc lacks the id of " + std::string(m.name)).c_str());
      // What leaves a port: the payload, padded to the next legal CAN FD length.
      const int frame = m.format == FrameFormat::fd ? fd_frame_bytes(m.payload_bytes) : m.payload_bytes;
      CHECK_TRUE(ntoa::hal::is_legal_frame_length(frame, m.format == FrameFormat::fd));
      LONGS_EQUAL(frame, dbc().at(id).length);
    }
  }
}

TEST(Dbc, DecodesWhatTheFirmwareEncodes) {
  std::mt19937_64 rng(71);
  for (int j = 1; j <= kJoints; ++j) {
    const DbcMessage& msg = dbc().at(kJointStateBase + j);
    const std::string p = "J" + std::to_string(j) + "_";
    E2eProtector tx(static_cast<std::uint16_t>(kJointStateBase + j));
    for (int n = 0; n < 2000; ++n) {
      const auto raw = static_cast<std::int64_t>(rng() % (2 * static_cast<std::uint64_t>(kPositionRawMax) + 1)) - kPositionRawMax;
      const JointStateWire s{raw, static_cast<std::int16_t>(rng())};
      std::uint8_t f[kJointStateBytes];
      encode_joint_state(s, f);
      tx.protect(f, sizeof f);
      const JointStateWire d = decode_joint_state(f);
      DOUBLES_EQUAL(std::ldexp(static_cast<double>(d.position_q32), -kPositionFractionBits), physical(msg.signals.at(p + "Position"), f), 1e-15);
      DOUBLES_EQUAL(d.velocity_mradps * kStateVelocityResolution_radps, physical(msg.signals.at(p + "Velocity"), f), 1e-12);
      DOUBLES_EQUAL(n % 16, physical(msg.signals.at(p + "Counter"), f), 0.0);
      DOUBLES_EQUAL(f[0], physical(msg.signals.at(p + "Crc"), f), 0.0);
    }
  }
  const DbcMessage& cmd = dbc().at(kJointCommandId);
  for (int n = 0; n < 2000; ++n) {
    JointCommandWire c{};
    for (int j = 0; j < kJoints; ++j) c.velocity_q28[j] = static_cast<std::int32_t>(rng());
    c.controller_state = static_cast<std::uint8_t>(rng() & 15);
    std::uint8_t f[kJointCommandBytes];
    encode_joint_command(c, f);
    const JointCommandWire d = decode_joint_command(f);
    for (int j = 0; j < kJoints; ++j) {
      DOUBLES_EQUAL(std::ldexp(d.velocity_q28[j], -kCommandFractionBits), physical(cmd.signals.at("CMD_Velocity" + std::to_string(j + 1)), f), 1e-15);
    }
    DOUBLES_EQUAL(d.controller_state, physical(cmd.signals.at("CMD_ControllerState"), f), 0.0);
  }
  const DbcMessage& cs = dbc().at(kControllerStateId);
  for (int n = 0; n < 500; ++n) {
    const ControllerStateWire w{static_cast<std::uint8_t>(rng() % 5), static_cast<std::uint8_t>(rng() % 5), static_cast<std::uint8_t>(rng()),
                                static_cast<std::uint16_t>(rng()), static_cast<std::uint16_t>(rng())};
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
