// Tests of the real-time pacer's logic with a fake clock (no timing in tests).
#include "sim_io/real_time_pacer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ssl::sim_io {
namespace {

struct FakeClock {
  std::int64_t now_ns = 1'000'000'000;
  std::vector<std::int64_t> sleeps;
  RealTimePacer pacer(double speed, std::int64_t max_lag_ns) {
    return RealTimePacer(
        speed, max_lag_ns, [this] { return now_ns; },
        [this](std::int64_t t) {
          sleeps.push_back(t);
          now_ns = t;  // the sleep ends at its deadline
        });
  }
};

TEST(RealTimePacer, SleepsUntilTheWallTimeOfEachSimulatedTime) {
  FakeClock clock;
  RealTimePacer pacer = clock.pacer(1.0, 200'000'000);
  pacer.start(0);
  clock.now_ns += 3'000'000;  // the step took 3 ms
  EXPECT_EQ(pacer.waitUntil(10'000'000), 0);
  ASSERT_EQ(clock.sleeps.size(), 1U);
  EXPECT_EQ(clock.sleeps[0], 1'010'000'000);
  EXPECT_EQ(pacer.waitUntil(20'000'000), 0);
  EXPECT_EQ(clock.sleeps[1], 1'020'000'000);
  EXPECT_EQ(pacer.stats().late, 0U);
}

TEST(RealTimePacer, SpeedScalesSimulatedTime) {
  FakeClock clock;
  RealTimePacer pacer = clock.pacer(4.0, 200'000'000);
  pacer.start(5'000'000'000);
  (void)pacer.waitUntil(5'400'000'000);  // 400 ms simulated = 100 ms of wall time at 4x
  EXPECT_EQ(clock.sleeps.at(0), 1'100'000'000);
}

TEST(RealTimePacer, ReportsLatenessAndReanchorsAfterAStall) {
  FakeClock clock;
  RealTimePacer pacer = clock.pacer(1.0, 100'000'000);
  pacer.start(0);
  clock.now_ns += 60'000'000;  // a 60 ms frame for a 50 ms period
  EXPECT_EQ(pacer.waitUntil(50'000'000), 10'000'000);
  EXPECT_TRUE(clock.sleeps.empty());
  // Catching up: the next target is still in the future.
  EXPECT_EQ(pacer.waitUntil(100'000'000), 0);
  EXPECT_EQ(clock.sleeps.back(), 1'100'000'000);
  // A 500 ms stall: late beyond max_lag, so the pacer re-anchors instead of racing.
  clock.now_ns += 500'000'000;
  EXPECT_EQ(pacer.waitUntil(150'000'000), 450'000'000);
  EXPECT_EQ(pacer.stats().re_anchored, 1U);
  EXPECT_EQ(pacer.waitUntil(200'000'000), 0);
  EXPECT_EQ(clock.sleeps.back(), 1'600'000'000 + 50'000'000);
  EXPECT_EQ(pacer.stats().late, 2U);
  EXPECT_EQ(pacer.stats().max_lag_ns, 450'000'000);
}

}  // namespace
}  // namespace ssl::sim_io
