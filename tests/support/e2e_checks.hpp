// SPDX-License-Identifier: Apache-2.0
// Checks shared by the tests of the two end-to-end profiles (protocol/e2e.hpp, protocol/e2e_long.hpp): a
// CRC against its catalogue check value and AUTOSAR's three published examples, and the counter's fault
// classes in order.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/e2e.hpp"

#include <CppUTest/TestHarness.h>

// crc(data, length) against its value over "123456789" and over AUTOSAR's examples 00 00 00 00,
// FF FF FF FF and F2 01 83.
template <typename Crc>
void check_crc_examples(Crc crc, unsigned check, unsigned zeros, unsigned ones, unsigned mixed) {
  const char* digits = "123456789";
  LONGS_EQUAL(check, crc(reinterpret_cast<const std::uint8_t*>(digits), 9));
  const std::uint8_t z[4] = {0, 0, 0, 0}, o[4] = {0xFF, 0xFF, 0xFF, 0xFF}, m[3] = {0xF2, 0x01, 0x83};
  LONGS_EQUAL(zeros, crc(z, 4));
  LONGS_EQUAL(ones, crc(o, 4));
  LONGS_EQUAL(mixed, crc(m, 3));
}

// With a checker that bridges one lost frame (max_delta 2): `next()` protects the sender's next frame,
// `check()` gives the checker the current one. The first is ok, the same again repeated, one lost
// ok_some_lost, two lost wrong_sequence.
template <typename Next, typename Check>
void check_counter_fault_classes(Next next, Check check) {
  using ntoa::protocol::E2eStatus;
  next();
  CHECK_TRUE(check() == E2eStatus::ok);
  CHECK_TRUE(check() == E2eStatus::repeated);
  next();
  next();
  CHECK_TRUE(check() == E2eStatus::ok_some_lost);
  next();
  next();
  next();
  CHECK_TRUE(check() == E2eStatus::wrong_sequence);
}
