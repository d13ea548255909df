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

TEST(WakeupUntil, ANotifiedValueOrAPassedDeadlineReturnsAtOnce) {
  Wakeup w;
  const std::uint32_t v0 = w.value();
  w.notify();
  EXPECT_TRUE(w.waitUntil(v0, monotonicNowNs() + kLongNs));  // the value is no longer v0
  const std::uint32_t v1 = w.value();
  EXPECT_FALSE(w.waitUntil(v1, monotonicNowNs() - 1'000'000));  // passed: no wait, no notify
  EXPECT_FALSE(w.waitUntil(v1, 0));
  EXPECT_FALSE(w.waitUntil(v1, -5));
}

// The deadline is absolute on CLOCK_MONOTONIC: a timed-out wait returns at it or after it,
// never before (the kernel may be late, on a loaded machine much later: no upper bound).
TEST(WakeupUntil, ATimeoutReturnsNotBeforeTheDeadline) {
  Wakeup w;
  const std::uint32_t v0 = w.value();
  for (int i = 0; i < 5; ++i) {
    const std::int64_t deadline = monotonicNowNs() + 2'000'000;
    bool timed_out = false;
    // A spurious wake-up (true with no notify) is allowed: look again, as a loop does.
    while (!timed_out) timed_out = !w.waitUntil(v0, deadline);
    EXPECT_GE(monotonicNowNs(), deadline);
  }
  EXPECT_EQ(w.value(), v0);
}

// On a fixed grid the k-th wake-up is at start + k * period or after it, whatever the time
// spent between them (here a 3 ms busy step in a 5 ms period): the deadlines do not move with
// the work. (How late the kernel wakes a thread is the machine's business: not asserted.)
TEST(WakeupUntil, AGridOfAbsoluteDeadlinesIsKept) {
  Wakeup w;
  const std::int64_t period = 5'000'000;
  const std::int64_t start = monotonicNowNs();
  constexpr int kCycles = 20;
  for (int k = 1; k <= kCycles; ++k) {
    const std::int64_t busy_until = monotonicNowNs() + 3'000'000;
    while (monotonicNowNs() < busy_until) {
    }
    const std::int64_t deadline = start + k * period;
    while (w.waitUntil(w.value(), deadline)) {
    }
    EXPECT_GE(monotonicNowNs(), deadline);
  }
  EXPECT_GE(monotonicNowNs() - start, kCycles * period);
}

// The same handoff as ConsumerSleepingOnItMissesNoItem, the consumer sleeping on far
// absolute deadlines: a lost notify would sleep out 30 s.
TEST(WakeupUntil, ConsumerSleepingUntilADeadlineMissesNoItem) {
  constexpr int kItems = 5000;
  rt::SpscRing<int, 4> ring;
  Wakeup data;
  Wakeup space;
  int timeouts = 0;
  std::thread producer([&] {
    for (int i = 0; i < kItems;) {
      const std::uint32_t seen = space.value();
      if (ring.tryPush(i)) {
        ++i;
        data.notify();
      } else {
        (void)space.waitUntil(seen, monotonicNowNs() + kLongNs);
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
    } else if (!data.waitUntil(seen, monotonicNowNs() + kLongNs)) {
      ++timeouts;
    }
  }
  producer.join();
  EXPECT_EQ(expected, kItems);
  EXPECT_EQ(timeouts, 0);
}

}  // namespace
}  // namespace ssl::auv_homing
