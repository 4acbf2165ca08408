// SPDX-License-Identifier: Apache-2.0
// ntoa/protocol/bus_load.hpp - worst-case frame durations (ISO 11898-1: classical CAN and CAN FD with bit
// rate switching, 11-bit identifiers, worst-case bit stuffing, 3-bit interframe space) and the bus load of
// the message table of an arm of J joints at a control period. docs/protocol.md quotes what this computes;
// a test keeps them in step. A control loop whose arm and period would load the bus beyond kMaxBusLoad is
// refused at configuration (control_loop.hpp).
#pragma once

#include "ntoa/protocol/frame_length.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::protocol {

struct BusTiming {
  double nominal_bps = 1e6;  // arbitration phase
  double data_bps = 5e6;     // CAN FD data phase (bit rate switch)
};

constexpr double kMaxBusLoad = 0.60;  // the budget: the rest is margin for retransmissions and other nodes

static_assert(kJointCommandFrameBytes == 32, "7 joints: JOINT_COMMAND's 30 bytes travel in a 32-byte frame");

// Classical base frame: 47 + 8 n bits without stuffing (incl. 3-bit IFS: 111 for n = 8), plus at most
// floor((34 + 8 n - 1) / 4) stuff bits over SOF .. CRC (24 for n = 8): 135.
constexpr int classical_frame_bits_worst(int payload) {
  const int stuffed_region = 34 + 8 * payload;  // SOF, id, RTR, IDE, r0, DLC, data, CRC
  return 47 + 8 * payload + (stuffed_region - 1) / 4;
}

// CAN FD base frame with BRS, worst case, in seconds. Nominal-rate part: SOF, 11-bit id, RRS, IDE, FDF,
// res, BRS (17 bits, up to 4 stuff bits), CRC delimiter, ACK, ACK delimiter, EOF (7), IFS (3).
// Data-rate part: ESI, DLC, data (dynamic stuffing, worst 1 per 4 bits), stuff count (4), CRC (17 bits up to
// 16 bytes, 21 above) with its fixed stuff bits (one per 4 bits plus one).
constexpr double fd_frame_seconds_worst(int payload, const BusTiming& t) {
  const int bytes = fd_frame_bytes(payload);
  const int nominal = 17 + 4 + 1 + 1 + 1 + 7 + 3;
  const int dynamic = 1 + 4 + 8 * bytes;
  const int crc = bytes <= 16 ? 17 : 21;
  const int data = dynamic + dynamic / 4 + 4 + crc + (4 + crc) / 4 + 1;
  return nominal / t.nominal_bps + data / t.data_bps;
}

constexpr double frame_seconds_worst(const MessageSpec& m, const BusTiming& t) {
  return m.format == FrameFormat::classical ? classical_frame_bits_worst(m.payload_bytes) / t.nominal_bps
                                            : fd_frame_seconds_worst(m.payload_bytes, t);
}

// Fraction of the bus time the J-joint table takes in its worst second at a control period of `period_us`:
// the cycle-locked messages at one per every_cycles periods, the events at their budgeted maximum.
template <int Joints = kJoints>
constexpr double worst_bus_load(const BusTiming& t, std::uint32_t period_us = 1000000u / kCycleRateHz) {
  double busy = 0;
  for (const MessageSpec& m : kMessageTableOf<Joints>) {
    const double rate =
        m.every_cycles == 0 ? m.max_per_second : (period_us == 0 ? 1e30 : 1e6 / (period_us * m.every_cycles));
    busy += m.count * rate * frame_seconds_worst(m, t);
  }
  return busy;
}

// The shortest control period, in whole microseconds, at which the J-joint table stays within kMaxBusLoad.
template <int Joints>
constexpr std::uint32_t min_period_us(const BusTiming& t) {
  std::uint32_t period = 1;
  while (worst_bus_load<Joints>(t, period) > kMaxBusLoad) ++period;
  return period;
}

}  // namespace ntoa::protocol
