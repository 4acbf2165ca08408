// SPDX-License-Identifier: Apache-2.0
// ntoa/sim/receive_tap.hpp - the soak's view of one receiver: a CanPort between the receiver and its bus
// port that records what the receiver's E2E check made of each cyclic frame, and accounts for every
// "repeated" reject by its cause.
//
// The verdict on a frame is read from the receiver's own reject counters, which change only while it
// handles a frame: the tap reads them when the receiver asks for the next frame (or at settle()), so each
// change belongs to the frame handed out before.
//
// A 4-bit alive counter cannot tell a repeat from a gap of 16 frames, so "repeated" has three legitimate
// causes: the second copy of a duplicated frame (identical to the frame just before it in the receiver's
// queue: the bus delivers both copies back to back), the receiver's own frame after a crafted frame with
// its counter, and a counter that wrapped over a gap of 16 or more cycles. A second copy is accepted only
// if its first copy was refused as out of sequence (a checker resynchronises and takes the next frame as
// its first). Anything else is unexplained.
#pragma once

#include <array>
#include <cstdint>

#include "ntoa/hal/can_port.hpp"
#include "ntoa/protocol/messages.hpp"

namespace ntoa::sim {

enum class E2eVerdict : std::uint8_t { none, accepted, out_of_range, repeated, wrong_sequence, wrong_crc };

// A receiver's reject counters as far as E2E goes; out_of_range: E2E-valid frames refused for their value.
struct E2eCounts {
  long repeated = 0, wrong_sequence = 0, wrong_crc = 0, out_of_range = 0;
};

class E2eCountSource {
 public:
  virtual E2eCounts e2e_counts() const = 0;

 protected:
  ~E2eCountSource() = default;
};

struct RepeatTally {
  long repeats = 0;              // frames the receiver refused as repeated, for any cause
  long copies = 0;               // second copies of duplicated frames
  long copies_rejected = 0;      // ... rejected as repeated: the duplicate detected
  long copies_after_resync = 0;  // ... accepted because the first copy was refused as out of sequence
  long after_crafted = 0;        // repeats of the receiver's own frame after a crafted frame with its counter
  long wrapped = 0;              // repeats after a gap of 16 or more cycles (the counter wrapped)
  long unexplained = 0;          // any other repeat, and second copies a checker accepted twice
  bool operator==(const RepeatTally& o) const {
    return repeats == o.repeats && copies == o.copies && copies_rejected == o.copies_rejected &&
           copies_after_resync == o.copies_after_resync && after_crafted == o.after_crafted && wrapped == o.wrapped &&
           unexplained == o.unexplained;
  }
  bool operator!=(const RepeatTally& o) const { return !(*this == o); }
};

class ReceiveTap final : public hal::CanPort {
 public:
  static constexpr int kMaxStreams = protocol::kMaxBusJoints;  // a controller's: one joint state per drive
  // Frames a counter wraps over at the earliest: 16 cycles, less one for a frame that arrived a cycle late.
  static constexpr long kWrapGapCycles = 15;

  // The cyclic streams this receiver checks, by CAN id.
  void attach(hal::CanPort& port, const std::uint32_t* stream_ids, int streams);
  // The receiver's counters (again after the receiver was replaced: counting starts from its values).
  void set_source(const E2eCountSource& source);
  void begin_cycle(long cycle);  // forgets the verdicts of the last cycle
  void settle();                 // the verdict on the last frame handed out, if not yet taken

  hal::CanStatus send(const hal::CanFrame& frame) override { return port_->send(frame); }
  hal::CanStatus receive(hal::CanFrame& frame) override;
  hal::BusState bus_state() const override { return port_->bus_state(); }

  // The verdict on the last frame of stream `index` (attach order) read this cycle; none if no frame came.
  E2eVerdict verdict(int index) const { return streams_[static_cast<std::size_t>(index)].cycle_verdict; }
  const RepeatTally& tally() const { return tally_; }

 private:
  struct Stream {
    std::uint32_t id = 0;
    long accepted_cycle = -1;            // when the checker last took a frame of this stream
    bool accepted_out_of_range = false;  // ... one refused afterwards for its value (a crafted frame)
    E2eVerdict cycle_verdict = E2eVerdict::none;
  };
  static E2eVerdict verdict_of(const E2eCounts& before, const E2eCounts& after);
  Stream* stream_of(std::uint32_t id);
  void account(Stream& s, E2eVerdict v);

  hal::CanPort* port_ = nullptr;
  const E2eCountSource* source_ = nullptr;
  std::array<Stream, kMaxStreams> streams_{};
  int stream_count_ = 0;
  long cycle_ = 0;
  E2eCounts counts_{};
  hal::CanFrame pending_{}, previous_{};
  bool has_pending_ = false, has_previous_ = false;
  bool pending_is_copy_ = false;
  E2eVerdict previous_verdict_ = E2eVerdict::none;  // of the frame before the pending one
  RepeatTally tally_{};
};

}  // namespace ntoa::sim
