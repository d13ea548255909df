// LoopTimer: the fixed grid, lateness, the skip catch-up policy, overruns (a fake clock).
#include "rt/loop_timer.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace ssl::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

LoopTimer makeTimer(std::int64_t period_ns) {
  auto t = LoopTimer::create(period_ns);
  EXPECT_TRUE(t.ok());
  return *t;
}

TEST(LoopTimer, RefusesANonPositivePeriod) {
  const auto t = LoopTimer::create(0);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message, "period_ns: must be > 0, got 0");
  EXPECT_FALSE(LoopTimer::create(-5).ok());
}

// Deadlines stay on start + k * period whatever the wake-up latency and the work time: the
// rate does not drift.
TEST(LoopTimer, DeadlinesStayOnTheGrid) {
  LoopTimer t = makeTimer(50 * kMs);
  t.start(1000 * kMs);
  EXPECT_EQ(t.nextWakeNs(), 1000 * kMs);
  std::int64_t now = 1000 * kMs;
  for (std::uint64_t k = 0; k < 100; ++k) {
    now = t.nextWakeNs() + static_cast<std::int64_t>(k % 7) * kMs;  // 0..6 ms late
    const CycleTiming c = t.beginCycle(now);
    EXPECT_EQ(c.cycle, k);
    EXPECT_EQ(c.scheduled_ns, 1000 * kMs + static_cast<std::int64_t>(k) * 50 * kMs);
    EXPECT_EQ(c.deadline_ns, c.scheduled_ns + 50 * kMs);
    EXPECT_EQ(c.lateness_ns, static_cast<std::int64_t>(k % 7) * kMs);
    EXPECT_EQ(c.skipped, 0U);
    EXPECT_FALSE(t.endCycle(now + 10 * kMs));
  }
  EXPECT_EQ(t.stats().cycles, 100U);
  EXPECT_EQ(t.stats().overruns, 0U);
  EXPECT_EQ(t.stats().skipped_cycles, 0U);
  EXPECT_EQ(t.stats().wake_latency.maxNs(), 6 * kMs);
  EXPECT_EQ(t.stats().execution.maxNs(), 10 * kMs);
}

// Work that ends after the next grid point is an overrun; the next cycle then runs late but
// is not skipped (it still has until its own deadline).
TEST(LoopTimer, OverrunLessThanAPeriodRunsTheNextCycleLate) {
  LoopTimer t = makeTimer(10 * kMs);
  t.start(0);
  t.beginCycle(0);
  EXPECT_TRUE(t.endCycle(13 * kMs));  // deadline 10 ms
  const CycleTiming c = t.beginCycle(13 * kMs);
  EXPECT_EQ(c.cycle, 1U);
  EXPECT_EQ(c.scheduled_ns, 10 * kMs);
  EXPECT_EQ(c.lateness_ns, 3 * kMs);
  EXPECT_EQ(c.skipped, 0U);
  EXPECT_EQ(c.deadline_ns, 20 * kMs);
  EXPECT_FALSE(t.endCycle(20 * kMs));  // ending exactly on the deadline is on time
  EXPECT_EQ(t.stats().overruns, 1U);
}

// Waking 3.5 periods late skips the 3 grid points that passed and runs the 4th, keeping the
// phase; the cycles are not run back to back.
TEST(LoopTimer, SkipsMissedCyclesAndKeepsThePhase) {
  LoopTimer t = makeTimer(10 * kMs);
  t.start(0);
  t.beginCycle(0);
  EXPECT_TRUE(t.endCycle(35 * kMs));
  const CycleTiming c = t.beginCycle(35 * kMs);
  EXPECT_EQ(c.skipped, 2U);  // cycles 1 (10 ms) and 2 (20 ms) never ran
  EXPECT_EQ(c.cycle, 3U);
  EXPECT_EQ(c.scheduled_ns, 30 * kMs);
  EXPECT_EQ(c.lateness_ns, 5 * kMs);
  EXPECT_EQ(c.deadline_ns, 40 * kMs);
  EXPECT_EQ(t.nextWakeNs(), 40 * kMs);
  t.endCycle(36 * kMs);
  const CycleTiming d = t.beginCycle(40 * kMs);
  EXPECT_EQ(d.cycle, 4U);
  EXPECT_EQ(d.skipped, 0U);
  EXPECT_EQ(t.stats().skipped_cycles, 2U);
  EXPECT_EQ(t.stats().cycles, 3U);
  EXPECT_EQ(t.stats().overruns, 1U);
}

// Waking exactly one period late is a skip of one cycle (that grid point has passed too).
TEST(LoopTimer, WakingExactlyOnePeriodLateSkipsOne) {
  LoopTimer t = makeTimer(10 * kMs);
  t.start(0);
  t.beginCycle(0);
  t.endCycle(1 * kMs);
  const CycleTiming c = t.beginCycle(20 * kMs);
  EXPECT_EQ(c.skipped, 1U);
  EXPECT_EQ(c.cycle, 2U);
  EXPECT_EQ(c.lateness_ns, 0);
}

TEST(LoopTimer, EarlyWakeupRunsTheScheduledCycleAndIsCounted) {
  LoopTimer t = makeTimer(10 * kMs);
  t.start(0);
  t.beginCycle(0);
  t.endCycle(1 * kMs);
  const CycleTiming c = t.beginCycle(9 * kMs);  // scheduled at 10 ms
  EXPECT_EQ(c.cycle, 1U);
  EXPECT_EQ(c.scheduled_ns, 10 * kMs);
  EXPECT_EQ(c.lateness_ns, 0);
  EXPECT_EQ(t.nextWakeNs(), 20 * kMs);
  EXPECT_EQ(t.stats().early_wakeups, 1U);
}

TEST(LoopTimer, BeginWithoutStartStartsTheGridThereAndEndWithoutBeginIsIgnored) {
  LoopTimer t = makeTimer(5 * kMs);
  EXPECT_FALSE(t.endCycle(100));
  const CycleTiming c = t.beginCycle(7 * kMs);
  EXPECT_EQ(c.cycle, 0U);
  EXPECT_EQ(c.scheduled_ns, 7 * kMs);
  EXPECT_EQ(t.nextWakeNs(), 12 * kMs);
  EXPECT_EQ(t.stats().execution.count(), 0U);
}

// A late start is a cycle that began a period or more after the grid point that was due; its
// lateness is measured from that grid point (before the skip), and the worst one is kept.
TEST(LoopTimer, LateStartsAndTheWorstLatenessAreCounted) {
  LoopTimer t = makeTimer(10 * kMs);
  t.start(0);
  t.beginCycle(0);
  t.endCycle(1 * kMs);
  t.beginCycle(13 * kMs);  // 3 ms late: late, but not a late start
  t.endCycle(14 * kMs);
  EXPECT_EQ(t.stats().late_starts, 0U);
  EXPECT_EQ(t.stats().worst_lateness_ns, 3 * kMs);
  t.beginCycle(55 * kMs);  // due at 20 ms: 35 ms late, 3 grid points skipped
  t.endCycle(56 * kMs);
  t.beginCycle(60 * kMs);  // on time again
  t.endCycle(61 * kMs);
  t.beginCycle(72 * kMs);  // 2 ms late
  EXPECT_EQ(t.stats().late_starts, 1U);
  EXPECT_EQ(t.stats().skipped_cycles, 3U);
  EXPECT_EQ(t.stats().worst_lateness_ns, 35 * kMs);
  EXPECT_EQ(t.stats().wake_latency.maxNs(), 5 * kMs);  // against the grid point that ran (50)
  // An early wake-up is not lateness.
  LoopTimer e = makeTimer(10 * kMs);
  e.start(0);
  e.beginCycle(0);
  e.beginCycle(4 * kMs);
  EXPECT_EQ(e.stats().worst_lateness_ns, 0);
  EXPECT_EQ(e.stats().late_starts, 0U);
}

TEST(DeadlineStats, MergeAddsCountersAndHistograms) {
  LoopTimer a = makeTimer(10 * kMs);
  LoopTimer b = makeTimer(10 * kMs);
  a.beginCycle(0);
  a.endCycle(12 * kMs);
  b.beginCycle(0);
  b.endCycle(1 * kMs);
  b.beginCycle(40 * kMs);
  b.endCycle(41 * kMs);
  DeadlineStats s = a.stats();
  s.merge(b.stats());
  EXPECT_EQ(s.cycles, 3U);
  EXPECT_EQ(s.overruns, 1U);
  EXPECT_EQ(s.skipped_cycles, 3U);
  EXPECT_EQ(s.late_starts, 1U);
  EXPECT_EQ(s.worst_lateness_ns, 30 * kMs);  // b's second cycle: due at 10 ms, began at 40
  EXPECT_EQ(s.execution.count(), 3U);
  EXPECT_EQ(s.execution.maxNs(), 12 * kMs);
}

}  // namespace
}  // namespace ssl::rt
