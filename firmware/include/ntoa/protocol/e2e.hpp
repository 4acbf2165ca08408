// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/e2e.hpp - end-to-end protection in the style of AUTOSAR E2E Profile 1. Byte 0 of every
// protected payload is a CRC-8 SAE J1850 over (data id low byte, data id high byte, payload bytes 1..n-1);
// the low nibble of byte 1 is a 4-bit alive counter. The data id (here: the frame's CAN id) never travels
// on the bus but is bound into the CRC, so a well-formed frame arriving under another id fails its check.
#pragma once

#include <cstdint>

#include "ntoa/enum_names.hpp"
#include "ntoa/protocol/crc8.hpp"

namespace ntoa::protocol {

enum class E2eStatus : std::uint8_t {
  ok,              // counter advanced by exactly 1
  ok_some_lost,    // counter advanced by 2 .. max_delta: frames were lost but the data is fresh
  wrong_crc,       // corrupted, or masquerade (valid layout from another data id)
  repeated,        // same counter as the last accepted frame
  wrong_sequence,  // counter advanced by more than max_delta (or went backwards)
  too_short,       // no room for CRC and counter: fewer than 2 bytes (3 in the CRC-16 profile, e2e_long.hpp)
  count
};

inline constexpr EnumNames<E2eStatus> kE2eStatusNames{
    {"ok", "ok_some_lost", "wrong_crc", "repeated", "wrong_sequence", "too_short"}};
static_assert(names_complete(kE2eStatusNames), "every E2eStatus has a name");
constexpr const char* to_string(E2eStatus s) { return enum_name(s, kE2eStatusNames); }

// The CRC register after the data id's two bytes: every frame of that id continues from it, so a sender
// and a checker keep it instead of the id (two bytes and a call less per frame).
constexpr std::uint8_t e2e_id_register(std::uint16_t data_id) {
  const std::uint8_t id[2] = {static_cast<std::uint8_t>(data_id & 0xFFu), static_cast<std::uint8_t>(data_id >> 8)};
  return crc8_update(kCrc8Init, id, 2);
}
constexpr std::uint8_t e2e_crc_from(std::uint8_t id_register, const std::uint8_t* payload, std::size_t length) {
  return static_cast<std::uint8_t>(crc8_update(id_register, payload + 1, length - 1) ^ kCrc8XorOut);
}
constexpr std::uint8_t e2e_crc(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length) {
  return e2e_crc_from(e2e_id_register(data_id), payload, length);
}

// Sender side: writes the counter (then advances it, mod 16) and the CRC into payload[0..1].
class E2eProtector {
 public:
  explicit constexpr E2eProtector(std::uint16_t data_id) : id_register_(e2e_id_register(data_id)) {}
  void protect(std::uint8_t* payload, std::size_t length) {
    protect(payload, length, counter_);
    counter_ = static_cast<std::uint8_t>((counter_ + 1u) & 0x0Fu);
  }
  // With a counter the sender derives itself: a drive uses the low nibble of the SYNC cycle it answers,
  // so the receiver can tell how old a sample is (docs/protocol.md).
  void protect(std::uint8_t* payload, std::size_t length, std::uint8_t counter) const {
    payload[1] = static_cast<std::uint8_t>((payload[1] & 0xF0u) | (counter & 0x0Fu));
    payload[0] = e2e_crc_from(id_register_, payload, length);
  }

 private:
  std::uint8_t id_register_;
  std::uint8_t counter_ = 0;
};

// The receiver's judgement of a counter of `Modulus` values (16 here, 256 in the CRC-16 profile of
// e2e_long.hpp) in a frame whose CRC held. The first counter (or the first after resync()) is accepted
// with any value; then one that advanced by 1 is ok, by 2 .. max_delta ok_some_lost.
template <unsigned Modulus>
class AliveCounter {
  static_assert(Modulus == 16 || Modulus == 256, "a nibble or a byte");

 public:
  explicit constexpr AliveCounter(std::uint8_t max_delta) : max_delta_(max_delta) {}
  E2eStatus judge(std::uint8_t counter) {
    if (!synchronised_) {
      synchronised_ = true;
      last_ = counter;
      return E2eStatus::ok;
    }
    const auto delta = static_cast<std::uint8_t>(static_cast<unsigned>(counter - last_) & (Modulus - 1u));
    if (delta == 0) return E2eStatus::repeated;
    if (delta > max_delta_) return E2eStatus::wrong_sequence;
    last_ = counter;
    return delta == 1 ? E2eStatus::ok : E2eStatus::ok_some_lost;
  }
  void resync() { synchronised_ = false; }

 private:
  std::uint8_t max_delta_;
  std::uint8_t last_ = 0;
  bool synchronised_ = false;
};

// Receiver side: checks CRC and counter.
class E2eChecker {
 public:
  constexpr E2eChecker(std::uint16_t data_id, std::uint8_t max_delta)
      : E2eChecker(IdRegister{e2e_id_register(data_id)}, max_delta) {}
  // Given e2e_id_register(data_id) (a constant where the id is one).
  static constexpr E2eChecker from_id_register(std::uint8_t id_register, std::uint8_t max_delta) {
    return E2eChecker(IdRegister{id_register}, max_delta);
  }

  E2eStatus check(const std::uint8_t* payload, std::size_t length) {
    if (length < 2) return E2eStatus::too_short;
    if (payload[0] != e2e_crc_from(id_register_, payload, length)) return E2eStatus::wrong_crc;
    return counter_.judge(payload[1] & 0x0Fu);
  }
  void resync() { counter_.resync(); }

 private:
  struct IdRegister {
    std::uint8_t value;
  };
  constexpr E2eChecker(IdRegister r, std::uint8_t max_delta) : id_register_(r.value), counter_(max_delta) {}

  std::uint8_t id_register_;
  AliveCounter<16> counter_;
};

}  // namespace ntoa::protocol
