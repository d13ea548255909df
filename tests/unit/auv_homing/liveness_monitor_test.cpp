// LivenessMonitor on hand-made heartbeat samples (time passed in: no thread, no clock).
#include "liveness_monitor.hpp"

#include <gtest/gtest.h>

namespace ssl::auv_homing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

LivenessBudgets budgets() {
  LivenessBudgets b;
  b.vision_ns = 200 * kMs;
  b.tracker_ns = 200 * kMs;
  b.control_ns = 100 * kMs;
  b.can_ns = 50 * kMs;
  return b;
}

// A run of samples: every thread beats once per sample unless told otherwise.
struct Feed {
  HeartbeatSample s;
  void beatAll() {
    for (auto& b : s.beats) ++b;
  }
  void beatAllBut(ServiceThread t) {
    for (std::size_t i = 0; i < kServiceThreads; ++i) {
      if (i != static_cast<std::size_t>(t)) ++s.beats[i];
    }
  }
};

TEST(LivenessMonitor, NotReadyUntilEveryThreadRanOnce) {
  LivenessMonitor m(budgets());
  Feed f;
  m.observe(f.s, 0);
  EXPECT_FALSE(m.allRanOnce());
  EXPECT_FALSE(m.allLive());
  for (ServiceThread t :
       {ServiceThread::kVision, ServiceThread::kTracker, ServiceThread::kControl}) {
    ++f.s.beats[static_cast<std::size_t>(t)];
    m.observe(f.s, 10 * kMs);
    EXPECT_FALSE(m.allRanOnce());
    EXPECT_TRUE(m.live(t));
    EXPECT_FALSE(m.live(ServiceThread::kCan));  // has not run: not live
  }
  ++f.s.beats[static_cast<std::size_t>(ServiceThread::kCan)];
  m.observe(f.s, 20 * kMs);
  EXPECT_TRUE(m.allRanOnce());
  EXPECT_TRUE(m.allLive());
}

// Each of vision, control and CAN in turn stops beating: live until its budget has passed,
// stalled after, live again at its next beat. The others stay live throughout.
TEST(LivenessMonitor, AThreadThatStopsBeatingIsStalledAfterItsBudget) {
  const LivenessBudgets b = budgets();
  for (ServiceThread t : {ServiceThread::kVision, ServiceThread::kControl, ServiceThread::kCan}) {
    SCOPED_TRACE(static_cast<int>(t));
    const std::int64_t budget = t == ServiceThread::kVision    ? b.vision_ns
                                : t == ServiceThread::kControl ? b.control_ns
                                                               : b.can_ns;
    LivenessMonitor m(b);
    Feed f;
    f.beatAll();
    m.observe(f.s, 0);
    ASSERT_TRUE(m.allLive());
    std::int64_t now = 0;
    for (; now <= budget; now += 10 * kMs) {  // its last beat at 0
      f.beatAllBut(t);
      m.observe(f.s, now);
      EXPECT_TRUE(m.allLive()) << now;
    }
    f.beatAllBut(t);
    m.observe(f.s, budget + 1);
    EXPECT_FALSE(m.live(t));
    EXPECT_FALSE(m.allLive());
    for (ServiceThread other : {ServiceThread::kVision, ServiceThread::kTracker,
                                ServiceThread::kControl, ServiceThread::kCan}) {
      if (other != t) {
        EXPECT_TRUE(m.live(other));
      }
    }
    f.beatAll();
    m.observe(f.s, 10 * budget);  // however long it was out, a beat makes it live again
    EXPECT_TRUE(m.allLive());
  }
}

// The tracker with nothing to take (no frame comes) is idle, not stalled: its observations
// count says so, whatever its beat does.
TEST(LivenessMonitor, AnIdleTrackerIsNotAStalledOne) {
  LivenessMonitor m(budgets());
  Feed f;
  f.beatAll();
  f.s.observations_pushed = 3;
  f.s.observations_consumed = 3;
  for (std::int64_t now = 0; now < 5000 * kMs; now += 10 * kMs) {
    f.beatAllBut(ServiceThread::kTracker);  // even with no beat at all
    m.observe(f.s, now);
    ASSERT_TRUE(m.allLive()) << now;
  }
}

// An observation the tracker does not take is a stall once it has waited longer than the
// budget; taking it (or any) makes the tracker live again.
TEST(LivenessMonitor, ATrackerThatLeavesAnObservationWaitingIsStalled) {
  const LivenessBudgets b = budgets();
  LivenessMonitor m(b);
  Feed f;
  f.beatAll();
  m.observe(f.s, 0);  // idle at 0
  f.s.observations_pushed = 1;
  std::int64_t now = 10 * kMs;
  for (; now <= b.tracker_ns; now += 10 * kMs) {
    f.beatAll();
    m.observe(f.s, now);
    EXPECT_TRUE(m.live(ServiceThread::kTracker)) << now;  // within the budget of its last idle
  }
  m.observe(f.s, b.tracker_ns + 1);
  EXPECT_FALSE(m.live(ServiceThread::kTracker));
  // Vision keeps handing over; the tracker takes some but not all: it advances, so live.
  f.s.observations_pushed = 5;
  f.s.observations_consumed = 2;
  m.observe(f.s, b.tracker_ns + 20 * kMs);
  EXPECT_TRUE(m.live(ServiceThread::kTracker));
  // Then nothing again for longer than the budget while two wait.
  m.observe(f.s, 2 * b.tracker_ns + 21 * kMs);
  EXPECT_FALSE(m.live(ServiceThread::kTracker));
  f.s.observations_consumed = 5;
  m.observe(f.s, 3 * b.tracker_ns);
  EXPECT_TRUE(m.live(ServiceThread::kTracker));
}

TEST(LivenessMonitor, BudgetsComeFromThePeriods) {
  // 20 fps, 100 ms acquire timeout, 20 Hz control, 1 kHz CAN.
  const LivenessBudgets b = livenessBudgetsFor(50 * kMs, 100 * kMs, 50 * kMs, 1 * kMs);
  EXPECT_EQ(b.vision_ns, 250 * kMs);
  EXPECT_EQ(b.tracker_ns, 250 * kMs);
  EXPECT_EQ(b.control_ns, 250 * kMs);
  EXPECT_EQ(b.can_ns, kMinLivenessBudgetNs);  // 20 ms: under the floor
  // A fast camera: vision's floor is twice its acquire timeout (it beats once per timeout).
  const LivenessBudgets fast = livenessBudgetsFor(5 * kMs, 100 * kMs, 10 * kMs, 5 * kMs);
  EXPECT_EQ(fast.vision_ns, 200 * kMs);
  EXPECT_EQ(fast.tracker_ns, kMinLivenessBudgetNs);
  EXPECT_EQ(fast.control_ns, kMinLivenessBudgetNs);
  EXPECT_EQ(fast.can_ns, 100 * kMs);
}

}  // namespace
}  // namespace ssl::auv_homing
