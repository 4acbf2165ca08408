// ntoa/protocol/crc16.hpp - CRC-16/CCITT-FALSE as used by AUTOSAR E2E Profile 5: polynomial 0x1021, initial
// value 0xFFFF, no final XOR, no reflection; check value over "123456789" is 0x29B1.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint16_t kCrc16Init = 0xFFFF;
constexpr std::uint16_t kCrc16Poly = 0x1021;

// Bit-serial update of the register by the top `bits` bits of `in` (the definition; the
// e2e_long test's reference).
constexpr std::uint16_t crc16_bits(std::uint16_t reg, std::uint8_t in, int bits) {
  return crc_shift<std::uint16_t, kCrc16Poly>(static_cast<std::uint16_t>(reg ^ (static_cast<unsigned>(in) << 8u)), bits);
}

// Continues a running CRC register over `data` (nibble table: crc_shift.hpp).
constexpr std::uint16_t crc16_update(std::uint16_t reg, const std::uint8_t* data, std::size_t length) {
  return crc_nibbles<std::uint16_t, kCrc16Poly>(reg, data, length);
}

constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t length) {
  return crc16_update(kCrc16Init, data, length);
}

}  // namespace ntoa::protocol
