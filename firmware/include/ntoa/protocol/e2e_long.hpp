// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/e2e_long.hpp - end-to-end protection for frames longer than 8 bytes, in the manner of
// AUTOSAR E2E Profile 5 (header at offset 0): bytes 0..1 carry a CRC-16/CCITT-FALSE (low byte first) over
// the payload's bytes 2..n-1 followed by the data id (low byte, high byte); byte 2 is an 8-bit counter.
// As in the CRC-8 profile (e2e.hpp), the data id (the frame's CAN id) never travels on the bus, so a
// well-formed frame arriving under another id fails its check; the statuses are the same.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ntoa/protocol/crc16.hpp"
#include "ntoa/protocol/e2e.hpp"

namespace ntoa::protocol {

constexpr std::size_t kE2eLongHeaderBytes = 3;  // CRC (2) and counter (1)

constexpr std::uint16_t e2e_long_crc(std::uint16_t data_id, const std::uint8_t* payload, std::size_t length) {
  const std::uint8_t id[2] = {static_cast<std::uint8_t>(data_id & 0xFFu), static_cast<std::uint8_t>(data_id >> 8)};
  return crc16_update(crc16_update(kCrc16Init, payload + 2, length - 2), id, 2);
}

// Sender side: writes the counter (then advances it, mod 256) and the CRC into payload[0..2]; a payload
// shorter than the header is left as it is.
class E2eLongProtector {
 public:
  explicit constexpr E2eLongProtector(std::uint16_t data_id) : data_id_(data_id) {}
  void protect(std::uint8_t* payload, std::size_t length) { protect(payload, length, counter_++); }
  // With a counter the sender derives itself: the controller's JOINT_COMMAND carries the low byte of the
  // SYNC cycle it answers (docs/protocol.md).
  void protect(std::uint8_t* payload, std::size_t length, std::uint8_t counter) const {
    if (length < kE2eLongHeaderBytes) return;
    payload[2] = counter;
    const std::uint16_t crc = e2e_long_crc(data_id_, payload, length);
    payload[0] = static_cast<std::uint8_t>(crc & 0xFFu);
    payload[1] = static_cast<std::uint8_t>(crc >> 8);
  }

 private:
  std::uint16_t data_id_;
  std::uint8_t counter_ = 0;
};

// Receiver side: checks CRC and counter (AliveCounter, e2e.hpp).
class E2eLongChecker {
 public:
  constexpr E2eLongChecker(std::uint16_t data_id, std::uint8_t max_delta) : data_id_(data_id), counter_(max_delta) {}

  E2eStatus check(const std::uint8_t* payload, std::size_t length) {
    if (length < kE2eLongHeaderBytes) return E2eStatus::too_short;
    const std::uint16_t crc = e2e_long_crc(data_id_, payload, length);
    if (payload[0] != (crc & 0xFFu) || payload[1] != (crc >> 8)) return E2eStatus::wrong_crc;
    return counter_.judge(payload[2]);
  }
  void resync() { counter_.resync(); }

 private:
  std::uint16_t data_id_;
  AliveCounter<256> counter_;
};

}  // namespace ntoa::protocol
