// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/crc16.hpp - CRC-16/CCITT-FALSE as used by AUTOSAR E2E Profile 5: polynomial 0x1021, initial
// value 0xFFFF, no final XOR, no reflection; check value over "123456789" is 0x29B1.
//
// A byte at a time without a table. A byte step is reg' = (reg << 8) ^ T(x) with x = (reg >> 8) ^ byte and
// T(x) the register x << 8 after eight shifts. The polynomial x^16 + x^12 + x^5 + 1 has its second term 12
// bits up, so of x's bits only the top four are shifted out a second time within the byte: with
// y = x ^ (x >> 4), T(x) = (y << 12) ^ (y << 5) ^ y, modulo 2^16. The test holds this to the bit-serial
// definition for every high byte of the register and every input byte (e2e_long_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/compiler.hpp"
#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint16_t kCrc16Init = 0xFFFF;
constexpr std::uint16_t kCrc16Poly = 0x1021;

// Bit-serial update of the register by the top `bits` bits of `in` (the definition; the
// e2e_long test's reference).
constexpr std::uint16_t crc16_bits(std::uint16_t reg, std::uint8_t in, int bits) {
  return crc_shift<std::uint16_t, kCrc16Poly>(static_cast<std::uint16_t>(reg ^ (static_cast<unsigned>(in) << 8u)),
                                              bits);
}

// Continues a running CRC register over `data`. One copy in flash, not one per frame kind it protects.
NTOA_NOINLINE constexpr std::uint16_t crc16_update(std::uint16_t reg, const std::uint8_t* data, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    unsigned y = (static_cast<unsigned>(reg) >> 8u) ^ data[i];
    y ^= y >> 4u;
    reg = static_cast<std::uint16_t>((static_cast<unsigned>(reg) << 8u) ^ (y << 12u) ^ (y << 5u) ^ y);
  }
  return reg;
}

constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t length) {
  return crc16_update(kCrc16Init, data, length);
}

}  // namespace ntoa::protocol
