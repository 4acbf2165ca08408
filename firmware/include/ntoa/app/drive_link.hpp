// SPDX-License-Identifier: Apache-2.0
// ntoa/app/drive_link.hpp - the control loop's seam to its drives: a drive-link profile is the one class that
// knows how the drives are spoken to (states in, commands out, their start-up and supervision on the bus).
// ControlLoop<..., Link> drives it through this lifecycle, and knows nothing of its frames:
//
//   configure(config, position_margin)   once, when the loop is configured (a refused configuration never
//                                        reaches it)
//   reset(config)                        on reset(): nothing fresh, every drive to be waited for again
//   begin_cycle(sender, cycles)          phase 1, at the cycle's due time (the ntoa-fd profile: SYNC)
//   receiver().age()                     phase 2 first: the held samples one cycle older
//   take(frame, cycles, model, config, rejects)
//                                        each received frame the cell does not own: true when it is the
//                                        link's (used, or refused into rejects), false for the loop to judge
//   receiver()                           the joints' samples: all_fresh(), first_stale_joint(), predict(),
//                                        count_stale(), sample_age(), stale_joint_cycles()
//   send_command(sender, qd, state, cycles)
//                                        the cycle's velocity command (zero outside OPERATIONAL)
//   publish(sender, waiting, state_changed, config)
//                                        after the command: the drives' start-up (ntoa-fd: NMT start)
//
// Every call does bounded work and none allocates. ntoa_fd_link.hpp is the default profile.
#pragma once

#include <type_traits>
#include <utility>

#include "ntoa/app/frame_sender.hpp"
#include "ntoa/app/loop_config.hpp"
#include "ntoa/app/loop_state.hpp"
#include "ntoa/hal/can_port.hpp"

namespace ntoa::app {

namespace detail {
template <typename Link, typename Scalar, typename = void>
struct HasDriveLinkLifecycle : std::false_type {};
template <typename Link, typename Scalar>
struct HasDriveLinkLifecycle<
    Link, Scalar,
    std::void_t<decltype(std::declval<Link&>().configure(std::declval<const LoopConfig&>(), std::declval<Scalar>())),
                decltype(std::declval<Link&>().reset(std::declval<const LoopConfig&>())),
                decltype(std::declval<Link&>().begin_cycle(std::declval<FrameSender&>(), std::uint64_t{})),
                decltype(std::declval<Link&>().publish(std::declval<FrameSender&>(), true, true,
                                                       std::declval<const LoopConfig&>())),
                decltype(std::declval<Link&>().receiver().age()), decltype(Link::kProfileName)>> : std::true_type {};
}  // namespace detail

// True when Link has the lifecycle above (the frame and command calls are checked where the loop uses them).
template <typename Link, typename Scalar>
inline constexpr bool is_drive_link_v = detail::HasDriveLinkLifecycle<Link, Scalar>::value;

}  // namespace ntoa::app
