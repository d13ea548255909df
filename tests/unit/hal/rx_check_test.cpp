// RxCheck and RxCheckTable: never seen, ok, lagging, timed out.
#include "hal/rx_check.hpp"

#include <gtest/gtest.h>

#include <array>

namespace ssl::hal {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(RxCheck, HealthFollowsArrivals) {
  RxCheck c({.expected_period_ns = 10 * kMs, .timeout_ns = 50 * kMs});
  EXPECT_EQ(c.health(0), RxHealth::kNeverSeen);
  for (int i = 0; i < 20; ++i) c.onReceived(i * 10 * kMs);
  const std::int64_t last = 190 * kMs;
  EXPECT_EQ(c.health(last + 5 * kMs), RxHealth::kOk);
  EXPECT_EQ(c.meanPeriodNs(), 10 * kMs);
  EXPECT_EQ(c.health(last + 16 * kMs), RxHealth::kLagging);  // one beat missed
  EXPECT_EQ(c.health(last + 50 * kMs), RxHealth::kLagging);
  EXPECT_EQ(c.health(last + 51 * kMs), RxHealth::kTimedOut);
  EXPECT_EQ(c.count(), 20u);
}

TEST(RxCheck, SlowStreamIsLaggingEvenRightAfterAMessage) {
  // Arrives every 20 ms where 10 ms are expected: the mean period gives it away.
  RxCheck c({.expected_period_ns = 10 * kMs, .timeout_ns = 100 * kMs});
  for (int i = 0; i < 20; ++i) c.onReceived(i * 20 * kMs);
  EXPECT_EQ(c.health(19 * 20 * kMs), RxHealth::kLagging);
  // It recovers once the stream is back to rate.
  for (int i = 0; i < 40; ++i) c.onReceived(380 * kMs + (i + 1) * 10 * kMs);
  EXPECT_EQ(c.health(780 * kMs), RxHealth::kOk);
}

TEST(RxCheckTable, WorstAndReport) {
  RxCheck imu({.expected_period_ns = 10 * kMs, .timeout_ns = 50 * kMs});
  RxCheck depth({.expected_period_ns = 100 * kMs, .timeout_ns = 500 * kMs});
  RxCheckTable table;
  ASSERT_TRUE(table.add("imu", imu));
  ASSERT_TRUE(table.add("depth", depth));
  EXPECT_EQ(table.worst(0), RxHealth::kNeverSeen);
  imu.onReceived(0);
  depth.onReceived(0);
  EXPECT_EQ(table.worst(5 * kMs), RxHealth::kOk);
  EXPECT_EQ(table.worst(20 * kMs), RxHealth::kLagging);   // imu
  EXPECT_EQ(table.worst(60 * kMs), RxHealth::kTimedOut);  // imu
  std::array<RxCheckReport, 4> lines{};
  ASSERT_EQ(table.report(60 * kMs, lines), 2u);
  EXPECT_STREQ(lines[0].name, "imu");
  EXPECT_EQ(lines[0].health, RxHealth::kTimedOut);
  EXPECT_EQ(lines[0].age_ns, 60 * kMs);
  EXPECT_EQ(lines[1].health, RxHealth::kOk);
  EXPECT_STREQ(toString(RxHealth::kLagging), "lagging");
}

}  // namespace
}  // namespace ssl::hal
