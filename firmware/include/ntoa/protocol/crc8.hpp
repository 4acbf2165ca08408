// ntoa/protocol/crc8.hpp - CRC-8 SAE J1850 as used by AUTOSAR E2E Profile 1: polynomial 0x1D, initial
// value 0xFF, final XOR 0xFF, no reflection; check value over "123456789" is 0x4B.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/crc_shift.hpp"

namespace ntoa::protocol {

constexpr std::uint8_t kCrc8Init = 0xFF;
constexpr std::uint8_t kCrc8XorOut = 0xFF;

constexpr std::uint8_t kCrc8Poly = 0x1D;

// Continues a running CRC register (before the final XOR) over `data` (nibble table: crc_shift.hpp).
constexpr std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t length) {
  return crc_nibbles<std::uint8_t, kCrc8Poly>(reg, data, length);
}

constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) {
  return static_cast<std::uint8_t>(crc8_update(kCrc8Init, data, length) ^ kCrc8XorOut);
}

}  // namespace ntoa::protocol
