// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/dbc_writer.hpp - the DBC file of the message table for an arm of J joints (firmware
// protocol/messages.hpp): every frame of the table with its id, its length on the wire (the CAN FD length
// that holds the payload), its sender and receivers, and the signals of its codec with their start bits,
// lengths, signs, resolutions and ranges. docs/ntoa.dbc is this output for the 7-joint arm (a test keeps
// them equal); `ntoa-dbc --joints J` writes another arm's.
#pragma once

#include <string>

namespace ntoa::sim {

// The DBC text for `joints` drives (1 .. protocol::kMaxBusJoints; anything else throws std::invalid_argument).
std::string dbc_text(int joints);

}  // namespace ntoa::sim
