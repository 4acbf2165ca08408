// ntoa/protocol/crc8.hpp - CRC-8 SAE J1850 as used by AUTOSAR E2E Profile 1: polynomial 0x1D, initial
// value 0xFF, final XOR 0xFF, no reflection; check value over "123456789" is 0x4B.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint8_t kCrc8Init = 0xFF;
constexpr std::uint8_t kCrc8XorOut = 0xFF;

// Bit-serial update of one byte: the definition (the table below is built from it).
constexpr std::uint8_t crc8_byte(std::uint8_t reg) { return crc_shift<std::uint8_t, 0x1D>(reg, 8); }

// 256-byte table computed at compile time: one lookup per byte instead of eight shift-xor steps
// (about 6x fewer instructions on a Cortex-M for the eight frames of each cycle).
struct Crc8Table {
  std::uint8_t entry[256];
  constexpr Crc8Table() : entry() {
    for (int i = 0; i < 256; ++i) entry[i] = crc8_byte(static_cast<std::uint8_t>(i));
  }
};
inline constexpr Crc8Table kCrc8Table{};

// Continues a running CRC register (before the final XOR) over `data`.
constexpr std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) reg = kCrc8Table.entry[static_cast<std::uint8_t>(reg ^ data[i])];
  return reg;
}

constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) {
  return static_cast<std::uint8_t>(crc8_update(kCrc8Init, data, length) ^ kCrc8XorOut);
}

}  // namespace ntoa::protocol
