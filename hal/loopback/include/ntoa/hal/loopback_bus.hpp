// SPDX-License-Identifier: Apache-2.0
// ntoa/hal/loopback_bus.hpp - an in-process CAN bus for tests and the simulator: fixed capacity, no heap,
// deterministic. Each node's port sees every frame the other nodes send (never its own, as on CAN), in
// order, unless a FaultHook decides otherwise: drop, corrupt, delay by some deliveries, duplicate, or
// reorder (swap with the next frame).
#pragma once

#include <array>
#include <cstddef>

#include "ntoa/hal/can_port.hpp"

namespace ntoa::hal {

enum class FaultAction : std::uint8_t { deliver, drop, corrupt, delay, duplicate, reorder };

class FaultHook {
 public:
  // Called once per sent frame. For delay, *delay_ticks says how many advance() calls to hold it.
  virtual FaultAction on_send(int sender, const CanFrame& frame, int& delay_ticks) = 0;

 protected:
  ~FaultHook() = default;  // not deleted through the interface: no deleting destructor, no operator delete
};

template <int MaxNodes, int QueueDepth>
class LoopbackBus {
 public:
  // Final with a public non-virtual destructor: never a base, never deleted through CanPort (a virtual
  // destructor would pull operator delete into the target images).
  class Port final : public CanPort {  // NOLINT(cppcoreguidelines-virtual-class-destructor)
   public:
    CanStatus send(const CanFrame& frame) override { return bus_->send_from(index_, frame); }
    CanStatus receive(CanFrame& frame) override { return bus_->pop(index_, frame); }
    BusState bus_state() const override { return bus_->state_; }

   private:
    friend class LoopbackBus;
    LoopbackBus* bus_ = nullptr;
    int index_ = 0;
  };

  // The port of node `index` (0 .. MaxNodes - 1).
  Port& port(int index) {
    Port& p = ports_[static_cast<std::size_t>(index)];
    p.bus_ = this;
    p.index_ = index;
    attached_[static_cast<std::size_t>(index)] = true;
    return p;
  }

  void set_fault_hook(FaultHook* hook) { hook_ = hook; }
  void set_bus_state(BusState s) { state_ = s; }

  // One bus tick: frames held back by `delay` move one tick closer to delivery.
  void advance() {
    for (std::size_t i = 0; i < delayed_count_;) {
      if (--delayed_[i].ticks <= 0) {
        deliver(delayed_[i].sender, delayed_[i].frame);
        delayed_[i] = delayed_[--delayed_count_];
      } else {
        ++i;
      }
    }
  }

  std::uint64_t sent() const { return sent_; }
  std::uint64_t overflows() const { return overflows_; }  // frames lost because a receive queue was full

 private:
  struct Queue {
    std::array<CanFrame, QueueDepth> items{};
    std::size_t head = 0, count = 0;
  };
  struct Delayed {
    CanFrame frame;
    int sender = 0;
    int ticks = 0;
  };

  CanStatus send_from(int sender, const CanFrame& frame) {
    if (!frame.is_valid()) return CanStatus::invalid_frame;
    if (state_ == BusState::bus_off) return CanStatus::bus_off;
    ++sent_;
    if (has_reordered_) {  // the frame held for a reorder goes out after this one
      // Copied out first: this frame may be held in its turn (found by the soak: a second reorder in a
      // row overwrote the held frame, losing it and delivering the new one twice).
      const CanFrame held = reordered_;
      const int held_sender = reordered_sender_;
      has_reordered_ = false;
      route(sender, frame);
      deliver(held_sender, held);
      return CanStatus::ok;
    }
    route(sender, frame);
    return CanStatus::ok;
  }

  void route(int sender, const CanFrame& frame) {
    int ticks = 0;
    const FaultAction action = hook_ != nullptr ? hook_->on_send(sender, frame, ticks) : FaultAction::deliver;
    switch (action) {
      case FaultAction::deliver: deliver(sender, frame); break;
      case FaultAction::drop: break;
      case FaultAction::corrupt: {
        CanFrame bad = frame;
        if (bad.length > 0) bad.data[bad.length / 2] = static_cast<std::uint8_t>(bad.data[bad.length / 2] ^ 0x10u);
        deliver(sender, bad);
        break;
      }
      case FaultAction::delay:
        if (delayed_count_ < delayed_.size())
          delayed_[delayed_count_++] = {frame, sender, ticks > 0 ? ticks : 1};
        else
          ++overflows_;
        break;
      case FaultAction::duplicate:
        deliver(sender, frame);
        deliver(sender, frame);
        break;
      case FaultAction::reorder:
        reordered_ = frame;
        reordered_sender_ = sender;
        has_reordered_ = true;
        break;
    }
  }

  void deliver(int sender, const CanFrame& frame) {
    for (int n = 0; n < MaxNodes; ++n) {
      if (n == sender || !attached_[static_cast<std::size_t>(n)]) continue;
      Queue& q = queues_[static_cast<std::size_t>(n)];
      if (q.count == QueueDepth) {
        ++overflows_;
        continue;
      }
      q.items[(q.head + q.count) % QueueDepth] = frame;
      ++q.count;
    }
  }

  CanStatus pop(int node, CanFrame& frame) {
    Queue& q = queues_[static_cast<std::size_t>(node)];
    if (q.count == 0) return CanStatus::would_block;
    frame = q.items[q.head];
    q.head = (q.head + 1) % QueueDepth;
    --q.count;
    return CanStatus::ok;
  }

  std::array<Port, MaxNodes> ports_{};
  std::array<bool, MaxNodes> attached_{};
  std::array<Queue, MaxNodes> queues_{};
  std::array<Delayed, QueueDepth> delayed_{};
  std::size_t delayed_count_ = 0;
  CanFrame reordered_{};
  int reordered_sender_ = 0;
  bool has_reordered_ = false;
  FaultHook* hook_ = nullptr;
  BusState state_ = BusState::error_active;
  std::uint64_t sent_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace ntoa::hal
