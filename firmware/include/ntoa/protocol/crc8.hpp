// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/crc8.hpp - CRC-8 SAE J1850 as used by AUTOSAR E2E Profile 1: polynomial 0x1D, initial
// value 0xFF, final XOR 0xFF, no reflection; check value over "123456789" is 0x4B.
//
// A byte at a time from two 16-entry tables (32 bytes of flash, where the byte table takes 256: on the
// Cortex-M3 flash is the scarcer budget). Eight shifts of the register are linear in it over GF(2), so the
// byte table's entry for v is the XOR of its entries for v's high and low nibbles: one step per byte
// instead of the two dependent nibble steps before (docs/performance.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/compiler.hpp"
#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint8_t kCrc8Init = 0xFF;
constexpr std::uint8_t kCrc8XorOut = 0xFF;

constexpr std::uint8_t kCrc8Poly = 0x1D;

// high[i]: the register i << 4 after eight shifts; low[i]: the register i after eight shifts.
struct Crc8NibbleTables {
  std::uint8_t high[16];
  std::uint8_t low[16];
  constexpr Crc8NibbleTables() : high(), low() {
    for (unsigned i = 0; i < 16; ++i) {
      high[i] = crc_shift<std::uint8_t, kCrc8Poly>(static_cast<std::uint8_t>(i << 4u), 8);
      low[i] = crc_shift<std::uint8_t, kCrc8Poly>(static_cast<std::uint8_t>(i), 8);
    }
  }
};
inline constexpr Crc8NibbleTables kCrc8Tables{};

// Continues a running CRC register (before the final XOR) over `data`. One copy in flash, not one per frame
// kind it protects.
NTOA_NOINLINE constexpr std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    const unsigned v = static_cast<unsigned>(reg ^ data[i]);
    reg = static_cast<std::uint8_t>(kCrc8Tables.high[v >> 4u] ^ kCrc8Tables.low[v & 0x0Fu]);
  }
  return reg;
}

constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) {
  return static_cast<std::uint8_t>(crc8_update(kCrc8Init, data, length) ^ kCrc8XorOut);
}

}  // namespace ntoa::protocol
