// Wakeup: a notify is never lost. A lost wake-up leaves its waiter asleep for the whole
// (long) timeout, which waitFor reports: the tests count those.
#include "auv_homing/wakeup.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "rt/spsc_ring.hpp"

namespace ssl::auv_homing {
namespace {

constexpr std::int64_t kLongNs = 30'000'000'000;  // 30 s: a lost wake-up would stall the test

TEST(Wakeup, NotifyChangesTheValueAndAWaitOnAnOldValueReturns) {
  Wakeup w;
  const std::uint32_t v0 = w.value();
  w.notify();
  EXPECT_NE(w.value(), v0);
  EXPECT_TRUE(w.waitFor(v0, kLongNs));  // at once: the value is no longer v0
  EXPECT_EQ(w.value(), v0 + 1);
}

TEST(Wakeup, ATimeoutReturnsWithoutANotify) {
  Wakeup w;
  const std::uint32_t v0 = w.value();
  EXPECT_FALSE(w.waitFor(v0, 1'000'000));  // 1 ms, nobody notifies: timed out
  EXPECT_FALSE(w.waitFor(v0, 0));          // no wait at all, and no notify
  EXPECT_EQ(w.value(), v0);
}

// A producer pushes 20000 items through a small ring, notifying after each; the consumer
// sleeps on the Wakeup whenever the ring is empty. Every item arrives, in order.
TEST(Wakeup, ConsumerSleepingOnItMissesNoItem) {
  constexpr int kItems = 20000;
  rt::SpscRing<int, 4> ring;
  Wakeup data;   // producer -> consumer: an item was pushed
  Wakeup space;  // consumer -> producer: an item was popped
  int producer_timeouts = 0;
  int consumer_timeouts = 0;
  std::thread producer([&] {
    for (int i = 0; i < kItems;) {
      const std::uint32_t seen = space.value();
      if (ring.tryPush(i)) {
        ++i;
        data.notify();
      } else {
        if (!space.waitFor(seen, kLongNs)) ++producer_timeouts;
      }
    }
  });
  int expected = 0;
  while (expected < kItems) {
    const std::uint32_t seen = data.value();
    int got = -1;
    if (ring.tryPop(&got)) {
      ASSERT_EQ(got, expected);
      ++expected;
      space.notify();
    } else {
      if (!data.waitFor(seen, kLongNs)) ++consumer_timeouts;
    }
  }
  producer.join();
  EXPECT_EQ(expected, kItems);
  EXPECT_EQ(producer_timeouts, 0);  // a lost wake-up sleeps out its whole 30 s
  EXPECT_EQ(consumer_timeouts, 0);
}

}  // namespace
}  // namespace ssl::auv_homing
