// Tests of the hal value types (CanFrame, ManualClock) and of GpioDebouncer.
#include <gtest/gtest.h>

#include "hal/camera.hpp"
#include "hal/can_bus.hpp"
#include "hal/can_frame.hpp"
#include "hal/clock.hpp"
#include "hal/gpio.hpp"
#include "hal/gpio_debouncer.hpp"

namespace ssl::hal {
namespace {

static_assert(std::is_trivially_copyable_v<CanFrame>);
static_assert(std::is_trivially_copyable_v<CameraFrame>);

TEST(CanFrame, ExtendedFactoryMasksIdAndSetsDlc) {
  const CanFrame f = CanFrame::extended(0xFFFFFFFFu, {1, 2, 3}, 42);
  EXPECT_EQ(f.id, 0x1FFFFFFFu);
  EXPECT_TRUE(f.isExtended());
  EXPECT_FALSE(f.isRtr());
  EXPECT_EQ(f.dlc, 3);
  EXPECT_EQ(f.data[2], 3);
  EXPECT_EQ(f.data[3], 0);
  EXPECT_EQ(f.timestamp_ns, 42);
  const CanFrame s = CanFrame::standard(0xFFF, {9});
  EXPECT_EQ(s.id, 0x7FFu);
  EXPECT_FALSE(s.isExtended());
}

TEST(CanFrame, SameContentIgnoresTimestampButNotBytes) {
  const CanFrame a = CanFrame::extended(0x123, {1, 2}, 1);
  CanFrame b = CanFrame::extended(0x123, {1, 2}, 2);
  EXPECT_TRUE(a.sameContent(b));
  b.data[1] = 7;
  EXPECT_FALSE(a.sameContent(b));
  EXPECT_FALSE(a.sameContent(CanFrame::standard(0x123, {1, 2})));
  EXPECT_FALSE(a.sameContent(CanFrame::extended(0x123, {1, 2, 0})));
}

TEST(ManualClock, MovesOnlyWhenTold) {
  ManualClock clock(5);
  EXPECT_EQ(clock.nowNs(), 5);
  clock.advance(10);
  EXPECT_EQ(clock.nowNs(), 15);
  clock.set(3);
  EXPECT_EQ(clock.nowNs(), 3);
}

TEST(SteadyClock, IsMonotonic) {
  SteadyClock clock;
  const std::int64_t a = clock.nowNs();
  const std::int64_t b = clock.nowNs();
  EXPECT_LE(a, b);
}

constexpr std::int64_t kMs = 1'000'000;

TEST(GpioDebouncer, CleanEdgeIsConfirmedAfterThePeriodWithItsRawTime) {
  GpioDebouncer d(5 * kMs, false);
  GpioEvent e;
  d.rawEdge(true, 100 * kMs);
  EXPECT_FALSE(d.poll(104 * kMs, e));  // not yet stable for 5 ms
  EXPECT_FALSE(d.level());
  ASSERT_TRUE(d.poll(105 * kMs, e));
  EXPECT_EQ(e.edge, GpioEdge::kRising);
  EXPECT_EQ(e.t_ns, 100 * kMs);
  EXPECT_TRUE(d.level());
  EXPECT_FALSE(d.poll(200 * kMs, e));
  EXPECT_EQ(d.events(), 1u);
  EXPECT_EQ(d.bounces(), 0u);
}

TEST(GpioDebouncer, BurstGivesOneEventStampedAtTheLastRawEdge) {
  GpioDebouncer d(5 * kMs, false);
  d.rawEdge(true, 0);
  d.rawEdge(false, 1 * kMs);
  d.rawEdge(true, 2 * kMs);
  GpioEvent e;
  EXPECT_FALSE(d.poll(6 * kMs, e));
  ASSERT_TRUE(d.poll(7 * kMs, e));
  EXPECT_EQ(e.t_ns, 2 * kMs);
  EXPECT_EQ(d.events(), 1u);
  EXPECT_EQ(d.bounces(), 2u);  // 3 raw edges = 1 event + 2 bounces
}

TEST(GpioDebouncer, GlitchThatReturnsGivesNoEvent) {
  GpioDebouncer d(5 * kMs, false);
  d.rawEdge(true, 0);
  d.rawEdge(false, 1 * kMs);
  GpioEvent e;
  EXPECT_FALSE(d.poll(100 * kMs, e));
  EXPECT_FALSE(d.level());
  EXPECT_EQ(d.events(), 0u);
  EXPECT_EQ(d.bounces(), 2u);
}

TEST(GpioDebouncer, EdgesBatchedWithoutPollingAreStillConfirmedInOrder) {
  GpioDebouncer d(5 * kMs, false);
  d.rawEdge(true, 0);
  d.rawEdge(false, 10 * kMs);  // the rising edge held 10 ms: confirmed on arrival of this one
  GpioEvent e;
  ASSERT_TRUE(d.poll(11 * kMs, e));
  EXPECT_EQ(e.edge, GpioEdge::kRising);
  EXPECT_FALSE(d.poll(11 * kMs, e));
  ASSERT_TRUE(d.poll(15 * kMs, e));
  EXPECT_EQ(e.edge, GpioEdge::kFalling);
  EXPECT_EQ(e.t_ns, 10 * kMs);
}

TEST(GpioDebouncer, RingKeepsTheNewestAndCountsOverflow) {
  GpioDebouncer d(0, false);
  bool level = false;
  const int n = static_cast<int>(GpioDebouncer::kQueueCapacity) + 3;
  for (int i = 0; i < n; ++i) {
    level = !level;
    d.rawEdge(level, i * kMs);
  }
  GpioEvent e;
  int got = 0;
  std::int64_t last_t = -1;
  while (d.poll(n * kMs, e)) {
    ++got;
    last_t = e.t_ns;
  }
  EXPECT_EQ(got, static_cast<int>(GpioDebouncer::kQueueCapacity));
  EXPECT_EQ(d.overflow(), 3u);
  EXPECT_EQ(last_t, (n - 1) * kMs);
}

}  // namespace
}  // namespace ssl::hal
