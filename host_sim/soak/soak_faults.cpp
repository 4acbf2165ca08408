// SPDX-License-Identifier: Apache-2.0
// soak_faults.cpp - the soak's own fault schedule and the intruder's frames (soak_faults.hpp).
#include "soak/soak_faults.hpp"

#include "ntoa/protocol/e2e.hpp"
#include "ntoa/protocol/messages.hpp"
#include "ntoa/scalar/scalar_traits.hpp"

namespace ntoa::soak {

Episode plan_episode(Random& rnd, int joints) {
  Episode e;
  if (rnd.chance(0.5)) e.silence = {rnd.in(1500, 9000), rnd.in(5, 300), static_cast<int>(rnd.in(1, joints)), 0};
  if (rnd.chance(0.3)) e.bus_off = {rnd.in(1500, 9000), rnd.in(2, 100), 0, 0};
  if (rnd.chance(0.5)) e.babble = {rnd.in(1500, 9000), rnd.in(5, 400), 0, static_cast<int>(rnd.in(1, 40))};
  if (rnd.chance(0.5)) e.out_of_range = {rnd.in(1500, 9000), rnd.in(1, 50), static_cast<int>(rnd.in(1, joints)), 0};
  return e;
}

void babble(hal::CanPort& port, Random& rnd, int rate, long& sent) {
  for (int k = 0; k < rate; ++k) {
    hal::CanFrame f;
    f.id = static_cast<std::uint32_t>(0x300 + rnd.in(0, 0xFF));
    f.length = static_cast<std::uint8_t>(rnd.in(0, 8));
    for (int i = 0; i < f.length; ++i) f.data[i] = static_cast<std::uint8_t>(rnd.next());
    if (port.send(f) == hal::CanStatus::ok) ++sent;
  }
}

void send_out_of_range(hal::CanPort& port, int joint, std::uint64_t cycle, Random& rnd) {
  std::uint8_t payload[protocol::kJointStateBytes];
  const double position = (rnd.chance(0.5) ? 1 : -1) * (kForgedFromRad + static_cast<double>(rnd.in(0, 900)) / 1000.0);
  protocol::encode_joint_state({ScalarTraits<double>::to_binary_fraction(position, protocol::kPositionFractionBits), 0},
                               payload);
  protocol::E2eProtector(static_cast<std::uint16_t>(protocol::kJointStateBase + joint))
      .protect(payload, sizeof payload, static_cast<std::uint8_t>(cycle & 0x0Fu));
  port.send(
      hal::make_frame(static_cast<std::uint32_t>(protocol::kJointStateBase + joint), payload, sizeof payload, true));
}

}  // namespace ntoa::soak
