// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/crc_shift.hpp - the bit-serial definition of a CRC without reflection (most significant bit
// first). The byte-at-a-time updates of the CRC-8 (crc8.hpp) and the CRC-16 (crc16.hpp) are derived from
// it, and their tests hold them to it for every register and byte.
#pragma once

#include <cstdint>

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

}  // namespace ntoa::protocol
