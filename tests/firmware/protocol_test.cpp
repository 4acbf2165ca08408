// SPDX-License-Identifier: Apache-2.0
// The wire protocol: CRC-8 SAE J1850 check values, every E2E fault class, codec round trips over the
// whole value range, and the bus-load arithmetic (which docs/protocol.md must quote exactly).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "ntoa/protocol/bus_load.hpp"
#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/scalar/fixed_math.hpp"
#include "e2e_checks.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::protocol;

TEST_GROUP(Protocol){};

TEST(Protocol, Crc8SaeJ1850CheckValues) {
  check_crc_examples([](const std::uint8_t* d, std::size_t n) { return crc8_sae_j1850(d, n); }, 0x4B, 0x59, 0x74, 0x37);
  // The two nibble tables' byte step against the bit-serial definition, for every register and byte.
  int mismatches = 0;
  for (unsigned reg = 0; reg < 256; ++reg) {
    for (unsigned byte = 0; byte < 256; ++byte) {
      const auto in = static_cast<std::uint8_t>(byte);
      const auto expected = crc_shift<std::uint8_t, kCrc8Poly>(static_cast<std::uint8_t>(reg ^ byte), 8);
      mismatches += crc8_update(static_cast<std::uint8_t>(reg), &in, 1) != expected ? 1 : 0;
    }
  }
  LONGS_EQUAL(0, mismatches);
}

TEST(Protocol, E2eDetectsEveryFaultClass) {
  E2eProtector tx(kJointStateBase + 3);
  E2eChecker rx(kJointStateBase + 3, 2);  // one lost frame may be bridged
  std::uint8_t f[kJointStateBytes];
  const auto next = [&] {
    encode_joint_state({123456, -250}, f);
    tx.protect(f, sizeof f);
  };
  check_counter_fault_classes(next, [&] { return rx.check(f, sizeof f); });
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
  encode_joint_state({1, 1}, m);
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
  std::mt19937_64 rng(61);
  const std::int64_t edges36[] = {0, 1, -1, kPositionRawMax, -kPositionRawMax, 12345678901, -9876543210};
  const std::int32_t edges32[] = {0, 1, -1, INT32_MAX, INT32_MIN, 123456789, -987654321};
  const std::int16_t edges16[] = {0, 1, -1, INT16_MAX, INT16_MIN};
  for (int n = 0; n < 20000; ++n) {
    const auto random36 =
        static_cast<std::int64_t>(rng() % (2 * static_cast<std::uint64_t>(kPositionRawMax) + 1)) - kPositionRawMax;
    const JointStateWire s{n < 7 ? edges36[n] : random36, n < 5 ? edges16[n] : static_cast<std::int16_t>(rng())};
    std::uint8_t f[kJointStateBytes];
    encode_joint_state(s, f);
    const JointStateWire d = decode_joint_state(f);
    CHECK_EQUAL(s.position_q32, d.position_q32);
    LONGS_EQUAL(s.velocity_mradps, d.velocity_mradps);
    LONGS_EQUAL(0, f[1] & 0x0F);  // the counter nibble stays free for E2E
    // Beyond the int36 range the encoder clamps instead of wrapping to the other sign.
    encode_joint_state({n % 2 ? (std::int64_t{1} << 40) : -(std::int64_t{1} << 40), 0}, f);
    CHECK_EQUAL(n % 2 ? kPositionRawMax : -kPositionRawMax, decode_joint_state(f).position_q32);
    JointCommandWire c{};
    for (int j = 0; j < kJoints; ++j)
      c.velocity_q28[j] = n < 7 ? edges32[(n + j) % 7] : static_cast<std::int32_t>(rng());
    c.controller_state = static_cast<std::uint8_t>(rng() & 0x0F);
    std::uint8_t g[kJointCommandBytes];
    encode_joint_command(c, g);
    const JointCommandWire e = decode_joint_command(g);
    for (int j = 0; j < kJoints; ++j) LONGS_EQUAL(c.velocity_q28[j], e.velocity_q28[j]);
    LONGS_EQUAL(c.controller_state, e.controller_state);
    const ControllerStateWire w{static_cast<std::uint8_t>(rng() & 0x0F), static_cast<std::uint8_t>(rng()),
                                static_cast<std::uint8_t>(rng()), static_cast<std::uint16_t>(rng()),
                                static_cast<std::uint16_t>(rng())};
    std::uint8_t h[kControllerStateBytes];
    encode_controller_state(w, h);
    const ControllerStateWire x = decode_controller_state(h);
    LONGS_EQUAL(w.state, x.state);
    LONGS_EQUAL(w.fault, x.fault);
    LONGS_EQUAL(w.step_status, x.step_status);
    LONGS_EQUAL(w.rejected_frames, x.rejected_frames);
    LONGS_EQUAL(w.overruns, x.overruns);
  }
}

TEST(Protocol, PositionWireIsBitExactForTheFixedPointController) {
  // A Q31.32 position crosses the bus unchanged; a double one within half a wire step (1.2e-10 rad).
  std::mt19937_64 rng(62);
  for (int n = 0; n < 10000; ++n) {
    const double theta = std::uniform_real_distribution<double>(-4.5, 4.5)(rng);
    const ntoa::Q32 q = ntoa::Q32::from_double(theta);
    const auto raw = ntoa::ScalarTraits<ntoa::Q32>::to_binary_fraction(q, kPositionFractionBits);
    CHECK_EQUAL(q.raw(), ntoa::ScalarTraits<ntoa::Q32>::from_binary_fraction(raw, kPositionFractionBits).raw());
    const auto rd = ntoa::ScalarTraits<double>::to_binary_fraction(theta, kPositionFractionBits);
    CHECK(std::abs(ntoa::ScalarTraits<double>::from_binary_fraction(rd, kPositionFractionBits) - theta) <=
          std::ldexp(1.0, -33));
    // Commands: Q31.32 -> 2^-28 rounds like the floating path.
    const double v = std::uniform_real_distribution<double>(-7.9, 7.9)(rng);
    const auto qv = ntoa::ScalarTraits<ntoa::Q32>::to_binary_fraction(ntoa::Q32::from_double(v), kCommandFractionBits);
    const auto dv = ntoa::ScalarTraits<double>::to_binary_fraction(v, kCommandFractionBits);
    CHECK(std::llabs(qv - dv) <= 1);
  }
}

namespace {
template <typename Float>
void check_round_to_int_matches_llround(std::uint64_t seed) {
  // The wire encoders' rounding (a 32-bit conversion inside +-2^31) against std::llround: ties, the
  // fast path's edges and values beyond it, where the 64-bit conversion takes over.
  // Every edge is a float, so each is exact in both types.
  const float edges[] = {0.5f,        -0.5f,        1.5f,          -1.5f,          2.5f,          -2.5f,
                         0.49999997f, -0.49999997f, 2147483520.0f, -2147483520.0f, 2147483648.0f, -2147483648.0f,
                         8388609.0f,  -8388609.0f,  1e12f,         -1e12f,         0.0f,          -0.0f};
  for (float edge : edges) {
    const auto x = static_cast<Float>(edge);
    CHECK_EQUAL(static_cast<long long>(std::llround(x)),
                static_cast<long long>(ntoa::ScalarTraits<Float>::round_to_int(x)));
  }
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 20000; ++n) {
    const auto x = static_cast<Float>(std::uniform_real_distribution<double>(-3e9, 3e9)(rng) / std::ldexp(1.0, n % 40));
    if (std::llround(x) != ntoa::ScalarTraits<Float>::round_to_int(x)) {
      std::printf("\n  round_to_int(%.17g)", static_cast<double>(x));
      FAIL("round_to_int differs from llround");
    }
  }
}
}  // namespace

TEST(Protocol, WireRoundingOfFloatingScalarsMatchesLlround) {
  check_round_to_int_matches_llround<float>(5);
  check_round_to_int_matches_llround<double>(6);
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
  // Per arm: the load at 1 kHz and the shortest period within 60 %, as the document's table gives them.
  const auto row = [](int joints, double load_at_1khz, std::uint32_t min_period) {
    char r[96];
    std::snprintf(r, sizeof r, "| %d | %.1f %% | %u us | %u Hz |", joints, 100 * load_at_1khz, min_period,
                  1000000u / min_period);
    return std::string(r);
  };
  const std::string rows[] = {row(6, worst_bus_load<6>(BusTiming{}), min_period_us<6>(BusTiming{})),
                              row(7, worst_bus_load<7>(BusTiming{}), min_period_us<7>(BusTiming{})),
                              row(8, worst_bus_load<8>(BusTiming{}), min_period_us<8>(BusTiming{})),
                              row(9, worst_bus_load<9>(BusTiming{}), min_period_us<9>(BusTiming{}))};
  for (const std::string& r : rows) {
    std::printf("\n  %s", r.c_str());
    if (text.str().find(r) == std::string::npos) FAIL(("docs/protocol.md lacks the row " + r).c_str());
  }
  CHECK(worst_bus_load<7>(BusTiming{}, min_period_us<7>(BusTiming{})) <= kMaxBusLoad);
  CHECK(worst_bus_load<7>(BusTiming{}, min_period_us<7>(BusTiming{}) - 1) > kMaxBusLoad);
}
