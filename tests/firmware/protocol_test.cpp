// The wire protocol: CRC-8 SAE J1850 check values, every E2E fault class, codec round trips over the
// whole value range, and the bus-load arithmetic (which docs/protocol.md must quote exactly).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/e2e.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::protocol;

TEST_GROUP(Protocol){};

TEST(Protocol, Crc8SaeJ1850CheckValues) {
  const char* check = "123456789";
  LONGS_EQUAL(0x4B, crc8_sae_j1850(reinterpret_cast<const std::uint8_t*>(check), 9));
  // AUTOSAR's published examples for CRC8 (SAE J1850).
  const std::uint8_t zeros[4] = {0, 0, 0, 0};
  LONGS_EQUAL(0x59, crc8_sae_j1850(zeros, 4));
  const std::uint8_t ones[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  LONGS_EQUAL(0x74, crc8_sae_j1850(ones, 4));
  const std::uint8_t mixed[3] = {0xF2, 0x01, 0x83};
  LONGS_EQUAL(0x37, crc8_sae_j1850(mixed, 3));
}

TEST(Protocol, E2eDetectsEveryFaultClass) {
  E2eProtector tx(kJointStateBase + 3);
  E2eChecker rx(kJointStateBase + 3, 2);  // one lost frame may be bridged
  std::uint8_t f[kJointStateBytes];
  const auto next = [&] {
    encode_joint_state({123456, -250, 5}, f);
    tx.protect(f, sizeof f);
  };
  next();
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::repeated);  // repetition
  next();
  next();  // one frame lost
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok_some_lost);
  next();
  next();
  next();  // two lost: beyond the tolerance
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::wrong_sequence);
  rx.resync();
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  // Every single-bit corruption of any byte is detected.
  next();
  for (std::size_t byte = 0; byte < sizeof f; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::uint8_t g[kJointStateBytes];
      std::memcpy(g, f, sizeof f);
      g[byte] = static_cast<std::uint8_t>(g[byte] ^ (1u << bit));
      CHECK_TRUE(rx.check(g, sizeof g) == E2eStatus::wrong_crc);
    }
  }
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  // Masquerade: a well-formed frame protected for joint 4 is rejected by joint 3's checker.
  E2eProtector other(kJointStateBase + 4);
  std::uint8_t m[kJointStateBytes];
  encode_joint_state({1, 1, 5}, m);
  other.protect(m, sizeof m);
  CHECK_TRUE(rx.check(m, sizeof m) == E2eStatus::wrong_crc);
  // Wrong sequence: an old frame replayed later.
  std::uint8_t old[kJointStateBytes];
  std::memcpy(old, f, sizeof f);
  next();
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  CHECK_TRUE(rx.check(old, sizeof old) == E2eStatus::wrong_sequence);
  CHECK_TRUE(rx.check(f, 1) == E2eStatus::too_short);
}

TEST(Protocol, CodecsRoundTripOverTheWholeRange) {
  std::mt19937 rng(61);
  const std::int32_t edges32[] = {0, 1, -1, INT32_MAX, INT32_MIN, 123456789, -987654321};
  const std::int16_t edges16[] = {0, 1, -1, INT16_MAX, INT16_MIN};
  for (int n = 0; n < 20000; ++n) {
    const JointStateWire s{n < 7 ? edges32[n] : static_cast<std::int32_t>(rng()),
                           n < 5 ? edges16[n] : static_cast<std::int16_t>(rng()), static_cast<std::uint8_t>(rng() & 0x0F)};
    std::uint8_t f[kJointStateBytes];
    encode_joint_state(s, f);
    const JointStateWire d = decode_joint_state(f);
    LONGS_EQUAL(s.position_urad, d.position_urad);
    LONGS_EQUAL(s.velocity_mradps, d.velocity_mradps);
    LONGS_EQUAL(s.drive_status, d.drive_status);
    JointCommandWire c{};
    for (int j = 0; j < kJoints; ++j) c.velocity_uradps[j] = n < 7 ? edges32[(n + j) % 7] : static_cast<std::int32_t>(rng());
    c.controller_state = static_cast<std::uint8_t>(rng() & 0x0F);
    std::uint8_t g[kJointCommandBytes];
    encode_joint_command(c, g);
    const JointCommandWire e = decode_joint_command(g);
    for (int j = 0; j < kJoints; ++j) LONGS_EQUAL(c.velocity_uradps[j], e.velocity_uradps[j]);
    LONGS_EQUAL(c.controller_state, e.controller_state);
  }
}

TEST(Protocol, BusLoadArithmetic) {
  // The design notes' figures for a classical 8-byte frame: 111 bits without stuffing, 135 worst case.
  LONGS_EQUAL(135, classical_frame_bits_worst(8));
  LONGS_EQUAL(111, classical_frame_bits_worst(8) - (34 + 8 * 8 - 1) / 4);
  // 14 classical frames (7 states + 7 commands) take 1.89 ms of every 1 ms cycle at 1 Mbit/s.
  CHECK(14 * classical_frame_bits_worst(8) / 1e6 > 1e-3);
  LONGS_EQUAL(32, fd_frame_bytes(static_cast<int>(kJointCommandBytes)));
  const double load = worst_bus_load(BusTiming{});
  std::printf("\n  worst-case bus load, CAN FD 1/5 Mbit/s, 1 kHz: %.1f %%", 100 * load);
  CHECK(load < 0.60);
  // docs/protocol.md quotes this figure; it must not drift from the table.
  std::ifstream doc(NTOA_SOURCE_DIR "/docs/protocol.md");
  std::stringstream text;
  text << doc.rdbuf();
  char quoted[64];
  std::snprintf(quoted, sizeof quoted, "worst-case load: %.1f %%", 100 * load);
  if (text.str().find(quoted) == std::string::npos) {
    std::printf("\n  docs/protocol.md must contain \"%s\"", quoted);
    FAIL("docs/protocol.md does not quote the computed bus load");
  }
}
