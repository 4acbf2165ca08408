// SPDX-License-Identifier: Apache-2.0
// The CRC-16 end-to-end profile for long frames (protocol/e2e_long.hpp, in the manner of AUTOSAR E2E
// Profile 5): CRC-16/CCITT-FALSE against its catalogue check value and AUTOSAR's published examples, the
// header's layout against a frame worked with Python's binascii.crc_hqx, every fault class (repetition,
// loss, sequence, masquerade, corruption: every 1- and 2-bit error of a 64-byte frame, every 3-bit error of
// a 16-byte one: the polynomial's Hamming distance of 4; the number of undetected 4-bit errors of a
// 64-byte frame, which docs/protocol.md's residual error rate uses) and the counter's wrap.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "ntoa/protocol/e2e_long.hpp"
#include "ntoa/protocol/messages.hpp"
#include "e2e_checks.hpp"

#include <CppUTest/TestHarness.h>

using namespace ntoa::protocol;

namespace {

// The bit-serial definition, a byte at a time.
std::uint16_t crc16_by_definition(const std::uint8_t* data, std::size_t length) {
  std::uint16_t reg = kCrc16Init;
  for (std::size_t i = 0; i < length; ++i) reg = crc16_bits(reg, data[i], 8);
  return reg;
}

// Whether a frame with the bits `flips` flipped passes the check (a fresh checker: the CRC alone decides).
template <std::size_t N>
bool passes_with_flips(const std::uint8_t (&frame)[N], std::uint16_t id, std::initializer_list<std::size_t> flips) {
  std::uint8_t g[N];
  std::memcpy(g, frame, N);
  for (const std::size_t bit : flips) g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1u << (bit % 8)));
  E2eLongChecker rx(id, 1);
  return rx.check(g, N) != E2eStatus::wrong_crc;
}

}  // namespace

TEST_GROUP(E2eLong){};

TEST(E2eLong, Crc16CcittFalseCheckValues) {
  check_crc_examples(crc16_ccitt_false, 0x29B1, 0x84C0, 0x1D0F, 0xD374);
  // The table-free byte step against the bit-serial definition: every high byte of the register (its low
  // byte only shifts up) with four low bytes, every input byte; then whole random messages.
  int mismatches = 0;
  for (unsigned high = 0; high < 256; ++high) {
    for (const unsigned low : {0x00u, 0xFFu, 0x5Au, 0xA5u}) {
      for (unsigned byte = 0; byte < 256; ++byte) {
        const auto reg = static_cast<std::uint16_t>(high << 8u | low);
        const auto in = static_cast<std::uint8_t>(byte);
        mismatches += crc16_update(reg, &in, 1) != crc16_bits(reg, in, 8) ? 1 : 0;
      }
    }
  }
  LONGS_EQUAL(0, mismatches);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    std::uint8_t data[64];
    const std::size_t length = rng() % 65;
    for (std::size_t i = 0; i < length; ++i) data[i] = static_cast<std::uint8_t>(rng());
    LONGS_EQUAL(crc16_by_definition(data, length), crc16_ccitt_false(data, length));
  }
}

// Bytes 0..15 = 0, 1, .., 15 with the counter (byte 2) at 7 and data id 0x0123: CRC 0xCBFA, from Python's
// binascii.crc_hqx(bytes 2..15 + [0x23, 0x01], 0xFFFF), stored low byte first.
TEST(E2eLong, TheHeaderIsTheProfilesLayout) {
  std::uint8_t f[16];
  for (int i = 0; i < 16; ++i) f[i] = static_cast<std::uint8_t>(i);
  E2eLongProtector tx(0x0123);
  for (int k = 0; k < 8; ++k) tx.protect(f, sizeof f);  // counters 0 .. 7
  LONGS_EQUAL(7, f[2]);
  LONGS_EQUAL(0xFA, f[0]);
  LONGS_EQUAL(0xCB, f[1]);
  for (int i = 3; i < 16; ++i) LONGS_EQUAL(i, f[i]);  // the data untouched
}

TEST(E2eLong, DetectsEveryFaultClass) {
  const std::uint16_t id = kJointCommandId;
  E2eLongProtector tx(id);
  E2eLongChecker rx(id, 2);  // one lost frame may be bridged
  std::uint8_t f[32] = {};
  const auto next = [&] {
    for (std::size_t i = kE2eLongHeaderBytes; i < sizeof f; ++i) f[i] = static_cast<std::uint8_t>(f[i] + 3 * i + 1);
    tx.protect(f, sizeof f);
  };
  check_counter_fault_classes(next, [&] { return rx.check(f, sizeof f); });
  rx.resync();
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  CHECK_TRUE(rx.check(f, 2) == E2eStatus::too_short);
  // Masquerade: the same frame under any other id of the message table fails.
  for (const std::uint16_t other :
       {kSyncId, kControllerStateId, static_cast<std::uint16_t>(kHeartbeatBase + kControllerNode),
        static_cast<std::uint16_t>(kJointStateBase + 1), static_cast<std::uint16_t>(kJointCommandId ^ 0x100u)}) {
    E2eLongChecker wrong(other, 2);
    CHECK_TRUE(wrong.check(f, sizeof f) == E2eStatus::wrong_crc);
  }
  // 16 frames lost: the counter is 8 bits wide, so this is a jump of 17, not a step of 1.
  for (int k = 0; k < 17; ++k) next();
  CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::wrong_sequence);
  rx.resync();
  // The counter wraps from 255 to 0 as one step.
  for (int k = 0; k < 300; ++k) {
    next();
    CHECK_TRUE(rx.check(f, sizeof f) == E2eStatus::ok);
  }
}

TEST(E2eLong, EveryErrorOfUpToThreeBitsIsDetected) {
  std::uint8_t long_frame[64] = {}, short_frame[16] = {};
  std::mt19937 rng(7);
  for (auto& b : long_frame) b = static_cast<std::uint8_t>(rng());
  for (auto& b : short_frame) b = static_cast<std::uint8_t>(rng());
  E2eLongProtector(kJointCommandId).protect(long_frame, sizeof long_frame);
  E2eLongProtector(kJointCommandId).protect(short_frame, sizeof short_frame);
  CHECK_TRUE(passes_with_flips(long_frame, kJointCommandId, {}));
  long undetected = 0, tried = 0;
  const std::size_t long_bits = 8 * sizeof long_frame, short_bits = 8 * sizeof short_frame;
  for (std::size_t a = 0; a < long_bits; ++a) {
    undetected += passes_with_flips(long_frame, kJointCommandId, {a}) ? 1 : 0;
    ++tried;
    for (std::size_t b = a + 1; b < long_bits; ++b, ++tried)
      undetected += passes_with_flips(long_frame, kJointCommandId, {a, b}) ? 1 : 0;
  }
  for (std::size_t a = 0; a < short_bits; ++a) {
    for (std::size_t b = a + 1; b < short_bits; ++b) {
      for (std::size_t c = b + 1; c < short_bits; ++c, ++tried)
        undetected += passes_with_flips(short_frame, kJointCommandId, {a, b, c}) ? 1 : 0;
    }
  }
  std::printf("\n  %ld 1- and 2-bit errors of a 64-byte frame and 3-bit errors of a 16-byte one, %ld undetected", tried,
              undetected);
  LONGS_EQUAL(0, undetected);
}

// The check is linear: for a protected frame, flipping a set of bits leaves the frame passing exactly when
// the XOR of the bits' own differences (stored check value XOR recomputed one, each bit flipped alone) is 0.
// Those of the 512 bits of a 64-byte frame (its check value's bits included, the data id's tail in the
// CRC) are distinct and non-zero, so each undetected 4-bit error {a, b, c, d} is one of the 3 ways to split
// it into two pairs with equal pair differences: A_4 = sum_v C(n_v, 2) / 3 over the pairs' values v. Checked
// against the checker itself on every 4-bit error of a 12-byte frame (96 bits, 3.3 million), and against
// an independent count in Python (83,713 on 64 bytes, 226 on 12).
namespace {
template <std::size_t N>
std::vector<std::uint16_t> bit_differences(const std::uint8_t (&frame)[N]) {
  std::vector<std::uint16_t> s;
  for (std::size_t bit = 0; bit < 8 * N; ++bit) {
    std::uint8_t g[N];
    std::memcpy(g, frame, N);
    g[bit / 8] = static_cast<std::uint8_t>(g[bit / 8] ^ (1u << (bit % 8)));
    const auto stored = static_cast<std::uint16_t>(g[0] | (g[1] << 8));
    s.push_back(static_cast<std::uint16_t>(stored ^ e2e_long_crc(kJointCommandId, g, N)));
  }
  return s;
}
long undetected_four_bit_errors(const std::vector<std::uint16_t>& s) {
  std::vector<long> pairs(65536, 0);
  for (std::size_t a = 0; a < s.size(); ++a) {
    for (std::size_t b = a + 1; b < s.size(); ++b) ++pairs[s[a] ^ s[b]];
  }
  long sum = 0;
  for (const long n : pairs) sum += n * (n - 1) / 2;
  return sum / 3;
}
}  // namespace

TEST(E2eLong, TheUndetectedFourBitErrorsAreCounted) {
  std::uint8_t small[12] = {}, large[64] = {};
  std::mt19937 rng(9);
  for (auto& b : small) b = static_cast<std::uint8_t>(rng());
  for (auto& b : large) b = static_cast<std::uint8_t>(rng());
  E2eLongProtector(kJointCommandId).protect(small, sizeof small);
  E2eLongProtector(kJointCommandId).protect(large, sizeof large);
  long brute = 0;
  const std::size_t bits = 8 * sizeof small;
  for (std::size_t a = 0; a < bits; ++a) {
    for (std::size_t b = a + 1; b < bits; ++b) {
      for (std::size_t c = b + 1; c < bits; ++c) {
        for (std::size_t d = c + 1; d < bits; ++d)
          brute += passes_with_flips(small, kJointCommandId, {a, b, c, d}) ? 1 : 0;
      }
    }
  }
  LONGS_EQUAL(brute, undetected_four_bit_errors(bit_differences(small)));
  const long a4 = undetected_four_bit_errors(bit_differences(large));
  std::printf("\n  undetected 4-bit errors: %ld of 12-byte frames, %ld of 64-byte frames (of %.3g 4-bit errors)", brute,
              a4, 512.0 * 511 * 510 * 509 / 24);
  LONGS_EQUAL(226, brute);  // the independent count
  LONGS_EQUAL(83713, a4);
}
