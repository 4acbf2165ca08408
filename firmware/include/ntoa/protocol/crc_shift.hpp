// ntoa/protocol/crc_shift.hpp - the bit-serial definition of a CRC without reflection (most significant bit
// first), and the 16-entry table built from it at compile time that the CRC-8 (crc8.hpp) and CRC-16
// (crc16.hpp) updates use: two lookups per byte, one per nibble (16 or 32 bytes of flash, where byte tables
// take 256 or 512: on the Cortex-M3 the flash is the scarcer budget).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/compiler.hpp"

namespace ntoa::protocol {

// The register after `bits` shifts, each XORed with the polynomial when the bit shifted out is set.
template <typename Reg, Reg Poly>
constexpr Reg crc_shift(Reg reg, int bits) {
  constexpr Reg top = static_cast<Reg>(Reg(1) << (8 * sizeof(Reg) - 1));
  for (int bit = 0; bit < bits; ++bit) {
    const auto shifted = static_cast<Reg>(reg << 1u);
    reg = (reg & top) != 0 ? static_cast<Reg>(shifted ^ Poly) : shifted;
  }
  return reg;
}

// entry[i]: the register i << (width - 4) after four shifts.
template <typename Reg, Reg Poly>
struct CrcNibbleTable {
  static constexpr unsigned kTopShift = 8 * sizeof(Reg) - 4;
  Reg entry[16];
  constexpr CrcNibbleTable() : entry() {
    for (unsigned i = 0; i < 16; ++i) entry[i] = crc_shift<Reg, Poly>(static_cast<Reg>(i << kTopShift), 4);
  }
};
template <typename Reg, Reg Poly>
inline constexpr CrcNibbleTable<Reg, Poly> kCrcNibbleTable{};

// Continues a running CRC register over `data`: each byte enters the register's top, then two shifts of
// four bits each take their table entry. One copy per CRC, not one per frame kind it protects (about 300 B
// less flash on the M3).
template <typename Reg, Reg Poly>
NTOA_NOINLINE constexpr Reg crc_nibbles(Reg reg, const std::uint8_t* data, std::size_t length) {
  constexpr unsigned kTop = CrcNibbleTable<Reg, Poly>::kTopShift;
  const Reg* table = kCrcNibbleTable<Reg, Poly>.entry;
  for (std::size_t i = 0; i < length; ++i) {
    reg = static_cast<Reg>(reg ^ static_cast<Reg>(static_cast<unsigned>(data[i]) << (kTop - 4u)));
    reg = static_cast<Reg>(static_cast<Reg>(reg << 4u) ^ table[reg >> kTop]);
    reg = static_cast<Reg>(static_cast<Reg>(reg << 4u) ^ table[reg >> kTop]);
  }
  return reg;
}

}  // namespace ntoa::protocol
