// SPDX-License-Identifier: Apache-2.0
// The loopback bus: delivery to every other node in order, never to the sender, bounded queues, and each
// fault action of the hook.
#include "ntoa/hal/loopback_bus.hpp"

#include <CppUTest/TestHarness.h>

namespace {

using Bus = ntoa::hal::LoopbackBus<3, 4>;

ntoa::hal::CanFrame frame(std::uint32_t id, std::uint8_t first) {
  ntoa::hal::CanFrame f;
  f.id = id;
  f.length = 8;
  f.data[0] = first;
  return f;
}

// Applies one scripted action to the n-th sent frame, deliver otherwise.
class Script final : public ntoa::hal::FaultHook {
 public:
  Script(int nth, ntoa::hal::FaultAction action, int ticks = 0) : nth_(nth), action_(action), ticks_(ticks) {}
  ntoa::hal::FaultAction on_send(int, const ntoa::hal::CanFrame&, int& delay_ticks) override {
    delay_ticks = ticks_;
    return count_++ == nth_ ? action_ : ntoa::hal::FaultAction::deliver;
  }

 private:
  int nth_;
  ntoa::hal::FaultAction action_;
  int ticks_;
  int count_ = 0;
};

std::uint8_t next_first_byte(ntoa::hal::CanPort& p) {
  ntoa::hal::CanFrame f;
  return p.receive(f) == ntoa::hal::CanStatus::ok ? f.data[0] : 0xEE;
}

}  // namespace

TEST_GROUP(Loopback){};

TEST(Loopback, DeliversToOthersInOrderNeverToTheSender) {
  Bus bus;
  auto& a = bus.port(0);
  auto& b = bus.port(1);
  auto& c = bus.port(2);
  CHECK_TRUE(a.send(frame(0x181, 1)) == ntoa::hal::CanStatus::ok);
  CHECK_TRUE(a.send(frame(0x182, 2)) == ntoa::hal::CanStatus::ok);
  LONGS_EQUAL(1, next_first_byte(b));
  LONGS_EQUAL(2, next_first_byte(b));
  LONGS_EQUAL(1, next_first_byte(c));
  ntoa::hal::CanFrame f;
  CHECK_TRUE(a.receive(f) == ntoa::hal::CanStatus::would_block);  // not its own frames
  CHECK_TRUE(b.receive(f) == ntoa::hal::CanStatus::would_block);
}

TEST(Loopback, FullQueuesCountOverflowsAndInvalidFramesAreRefused) {
  Bus bus;
  auto& a = bus.port(0);
  bus.port(1);
  for (int i = 0; i < 6; ++i) a.send(frame(0x100, static_cast<std::uint8_t>(i)));
  LONGS_EQUAL(2, bus.overflows());
  ntoa::hal::CanFrame bad = frame(0x800, 0);  // 12-bit id
  CHECK_TRUE(a.send(bad) == ntoa::hal::CanStatus::invalid_frame);
  bad = frame(0x100, 0);
  bad.length = 12;  // too long for a classical frame
  CHECK_TRUE(a.send(bad) == ntoa::hal::CanStatus::invalid_frame);
  bus.set_bus_state(ntoa::hal::BusState::bus_off);
  CHECK_TRUE(a.send(frame(0x100, 0)) == ntoa::hal::CanStatus::bus_off);
  CHECK_TRUE(a.bus_state() == ntoa::hal::BusState::bus_off);
}

// A two-node bus whose hook applies `action` to the first frame sent.
struct ScriptedBus {
  explicit ScriptedBus(ntoa::hal::FaultAction action, int ticks = 0) : script(0, action, ticks) {
    bus.set_fault_hook(&script);
  }
  Bus bus;
  Script script;
  ntoa::hal::CanPort& a = bus.port(0);
  ntoa::hal::CanPort& b = bus.port(1);
};

TEST(Loopback, FaultActions) {
  using A = ntoa::hal::FaultAction;
  {
    ScriptedBus t(A::drop);
    t.a.send(frame(1, 10));
    t.a.send(frame(1, 11));
    LONGS_EQUAL(11, next_first_byte(t.b));
    LONGS_EQUAL(0xEE, next_first_byte(t.b));
  }
  {
    ScriptedBus t(A::corrupt);
    t.a.send(frame(1, 10));
    ntoa::hal::CanFrame f;
    CHECK_TRUE(t.b.receive(f) == ntoa::hal::CanStatus::ok);
    LONGS_EQUAL(0x10, f.data[4]);  // one bit flipped in the middle of the payload
  }
  {
    ScriptedBus t(A::duplicate);
    t.a.send(frame(1, 10));
    LONGS_EQUAL(10, next_first_byte(t.b));
    LONGS_EQUAL(10, next_first_byte(t.b));
  }
  {
    ScriptedBus t(A::delay, 2);
    t.a.send(frame(1, 10));
    t.a.send(frame(1, 11));
    LONGS_EQUAL(11, next_first_byte(t.b));
    t.bus.advance();
    LONGS_EQUAL(0xEE, next_first_byte(t.b));
    t.bus.advance();
    LONGS_EQUAL(10, next_first_byte(t.b));  // two ticks late
  }
  {
    ScriptedBus t(A::reorder);
    t.a.send(frame(1, 10));
    t.a.send(frame(1, 11));
    LONGS_EQUAL(11, next_first_byte(t.b));
    LONGS_EQUAL(10, next_first_byte(t.b));
  }
}

// Found by the soak: two reorders in a row lost the first held frame and delivered the second twice.
class ReorderFirstTwo final : public ntoa::hal::FaultHook {
 public:
  ntoa::hal::FaultAction on_send(int, const ntoa::hal::CanFrame&, int&) override {
    return count_++ < 2 ? ntoa::hal::FaultAction::reorder : ntoa::hal::FaultAction::deliver;
  }

 private:
  int count_ = 0;
};

TEST(Loopback, TwoReordersInARowLoseNothing) {
  Bus bus;
  ReorderFirstTwo hook;
  bus.set_fault_hook(&hook);
  auto& a = bus.port(0);
  auto& b = bus.port(1);
  a.send(frame(1, 10));  // held
  a.send(frame(1, 11));  // held in its turn; 10 goes out
  a.send(frame(1, 12));  // 12, then 11
  LONGS_EQUAL(10, next_first_byte(b));
  LONGS_EQUAL(12, next_first_byte(b));
  LONGS_EQUAL(11, next_first_byte(b));
  LONGS_EQUAL(0xEE, next_first_byte(b));  // nothing else: no frame lost, none twice
}

// A payload no frame can carry gives a frame every port refuses, never a shorter frame that would go out.
TEST(Loopback, PayloadsNoFrameCanCarryAreRefused) {
  std::uint8_t payload[300] = {};
  for (std::uint8_t& b : payload) b = 0xA5;
  struct Case {
    std::size_t bytes;
    bool fd;
    bool legal;
  } cases[] = {{8, false, true}, {9, false, false}, {264, false, false},   {30, true, true},
               {64, true, true}, {65, true, false}, {256 + 8, true, false}};
  for (const Case& c : cases) {
    Bus bus;
    bus.port(1);
    const ntoa::hal::CanFrame f = ntoa::hal::make_frame(0x123, payload, c.bytes, c.fd);
    CHECK_EQUAL(c.legal, f.is_valid());
    CHECK_EQUAL(c.legal, bus.port(0).send(f) == ntoa::hal::CanStatus::ok);
  }
}
