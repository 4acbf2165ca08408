// ntoa/protocol/crc8.hpp - CRC-8 SAE J1850 as used by AUTOSAR E2E Profile 1: polynomial 0x1D, initial
// value 0xFF, final XOR 0xFF, no reflection; check value over "123456789" is 0x4B.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ntoa::protocol {

constexpr std::uint8_t kCrc8Init = 0xFF;
constexpr std::uint8_t kCrc8XorOut = 0xFF;

// Continues a running CRC register (before the final XOR) over `data`.
constexpr std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    reg = static_cast<std::uint8_t>(reg ^ data[i]);
    for (int bit = 0; bit < 8; ++bit) {
      reg = static_cast<std::uint8_t>((reg & 0x80u) != 0 ? (reg << 1) ^ 0x1Du : reg << 1);
    }
  }
  return reg;
}

constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t length) {
  return static_cast<std::uint8_t>(crc8_update(kCrc8Init, data, length) ^ kCrc8XorOut);
}

}  // namespace ntoa::protocol
