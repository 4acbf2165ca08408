// SPDX-License-Identifier: Apache-2.0
// receive_tap.cpp - the soak's tap in front of a receiver (receive_tap.hpp): each cyclic frame's E2E verdict read
// from the receiver's reject counters, and each "repeated" reject put down to a copy, a crafted frame or a wrap.
#include "ntoa/sim/receive_tap.hpp"

#include <algorithm>

namespace ntoa::sim {

namespace {

bool same_frame(const hal::CanFrame& a, const hal::CanFrame& b) {
  return a.id == b.id && a.length == b.length && a.fd == b.fd && std::equal(a.data, a.data + a.length, b.data);
}

}  // namespace

void ReceiveTap::attach(hal::CanPort& port, const std::uint32_t* stream_ids, int streams) {
  port_ = &port;
  stream_count_ = std::min(streams, kMaxStreams);
  for (int i = 0; i < stream_count_; ++i) streams_[static_cast<std::size_t>(i)] = Stream{stream_ids[i]};
}

void ReceiveTap::set_source(const E2eCountSource& source) {
  source_ = &source;
  counts_ = source.e2e_counts();
  has_pending_ = false;
}

void ReceiveTap::begin_cycle(long cycle) {
  cycle_ = cycle;
  for (Stream& s : streams_) s.cycle_verdict = E2eVerdict::none;
}

hal::CanStatus ReceiveTap::receive(hal::CanFrame& frame) {
  settle();
  const hal::CanStatus status = port_->receive(frame);
  if (status != hal::CanStatus::ok) return status;
  pending_is_copy_ = has_previous_ && same_frame(frame, previous_);
  pending_ = frame;
  previous_ = frame;
  has_pending_ = has_previous_ = true;
  return status;
}

E2eVerdict ReceiveTap::verdict_of(const E2eCounts& before, const E2eCounts& after) {
  if (after.repeated != before.repeated) return E2eVerdict::repeated;
  if (after.wrong_sequence != before.wrong_sequence) return E2eVerdict::wrong_sequence;
  if (after.wrong_crc != before.wrong_crc) return E2eVerdict::wrong_crc;
  if (after.out_of_range != before.out_of_range) return E2eVerdict::out_of_range;
  return E2eVerdict::accepted;
}

ReceiveTap::Stream* ReceiveTap::stream_of(std::uint32_t id) {
  for (int i = 0; i < stream_count_; ++i) {
    if (streams_[static_cast<std::size_t>(i)].id == id) return &streams_[static_cast<std::size_t>(i)];
  }
  return nullptr;
}

void ReceiveTap::settle() {
  if (!has_pending_ || source_ == nullptr) return;
  has_pending_ = false;
  const E2eCounts now = source_->e2e_counts();
  const E2eVerdict v = verdict_of(counts_, now);
  counts_ = now;
  Stream* s = stream_of(pending_.id);
  if (s != nullptr) account(*s, v);
  previous_verdict_ = s != nullptr ? v : E2eVerdict::none;
}

void ReceiveTap::account(Stream& s, E2eVerdict v) {
  s.cycle_verdict = v;
  const bool taken = v == E2eVerdict::accepted || v == E2eVerdict::out_of_range;
  if (v == E2eVerdict::repeated) ++tally_.repeats;
  if (pending_is_copy_) {
    ++tally_.copies;
    if (v == E2eVerdict::repeated)
      ++tally_.copies_rejected;
    else if (taken && previous_verdict_ == E2eVerdict::wrong_sequence)
      ++tally_.copies_after_resync;
    else
      ++tally_.unexplained;
  } else if (v == E2eVerdict::repeated) {
    if (s.accepted_out_of_range)
      ++tally_.after_crafted;
    else if (s.accepted_cycle >= 0 && cycle_ - s.accepted_cycle >= kWrapGapCycles)
      ++tally_.wrapped;
    else
      ++tally_.unexplained;
  }
  if (taken) {
    s.accepted_cycle = cycle_;
    s.accepted_out_of_range = v == E2eVerdict::out_of_range;
  }
}

}  // namespace ntoa::sim
