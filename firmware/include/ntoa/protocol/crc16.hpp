// ntoa/protocol/crc16.hpp - CRC-16/CCITT-FALSE as used by AUTOSAR E2E Profile 5: polynomial 0x1021, initial
// value 0xFFFF, no final XOR, no reflection; check value over "123456789" is 0x29B1.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint16_t kCrc16Init = 0xFFFF;

// Bit-serial update of the register by the top `bits` bits of `in` (the definition the table is built from).
constexpr std::uint16_t crc16_bits(std::uint16_t reg, std::uint8_t in, int bits) {
  return crc_shift<std::uint16_t, 0x1021>(static_cast<std::uint16_t>(reg ^ (static_cast<unsigned>(in) << 8u)), bits);
}

// A 16-entry table (32 bytes of flash, against 512 for a byte table): two lookups per byte, one per nibble.
struct Crc16NibbleTable {
  std::uint16_t entry[16];
  constexpr Crc16NibbleTable() : entry() {
    for (int i = 0; i < 16; ++i) entry[i] = crc16_bits(0, static_cast<std::uint8_t>(i << 4), 4);
  }
};
inline constexpr Crc16NibbleTable kCrc16Table{};

// Continues a running CRC register over `data`.
constexpr std::uint16_t crc16_update(std::uint16_t reg, const std::uint8_t* data, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    for (int half = 0; half < 2; ++half) {
      const unsigned nibble = half == 0 ? data[i] >> 4u : data[i] & 0x0Fu;
      reg = static_cast<std::uint16_t>((reg << 4u) ^ kCrc16Table.entry[(reg >> 12u) ^ nibble]);
    }
  }
  return reg;
}

constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t length) {
  return crc16_update(kCrc16Init, data, length);
}

}  // namespace ntoa::protocol
