// AttitudeHistory: the ring of IMU samples, the nearest sample and the gyro integration.
#include "tracking/attitude_history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace ssl::tracking {
namespace {

constexpr std::int64_t kMs = 1'000'000;

AttitudeSample sample(std::int64_t t_ns, const Eigen::Vector3d& rate = Eigen::Vector3d::Zero(),
                      double yaw_rad = 0.0) {
  AttitudeSample s;
  s.t_ns = t_ns;
  s.rate_body_rad_s = rate;
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return s;
}

// The rotation angle of q about the axis (signed), q assumed to turn about it.
double angleAbout(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis().dot(axis);
}

TEST(AttitudeHistory, EmptyHasNoNearestAndNoRotation) {
  const AttitudeHistory h;
  EXPECT_TRUE(h.empty());
  EXPECT_EQ(h.size(), 0U);
  EXPECT_EQ(h.nearest(0), nullptr);
  Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);  // untouched on failure
  EXPECT_FALSE(h.gyroRotation(0, 100 * kMs, q));
  EXPECT_EQ(q.coeffs(), Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0).coeffs());
}

TEST(AttitudeHistory, SingleSampleIsNearestToEveryTime) {
  AttitudeHistory h;
  h.push(sample(50 * kMs));
  ASSERT_EQ(h.size(), 1U);
  for (const std::int64_t t : {std::int64_t{0}, 50 * kMs, 10'000 * kMs, -5 * kMs}) {
    ASSERT_NE(h.nearest(t), nullptr);
    EXPECT_EQ(h.nearest(t)->t_ns, 50 * kMs);
  }
}

TEST(AttitudeHistory, SingleSampleRateIsHeldAfterIt) {
  AttitudeHistory h;
  h.push(sample(100 * kMs, Eigen::Vector3d(0.0, 0.0, 0.5)));
  Eigen::Quaterniond q;
  // t0 before the only sample: the history does not reach back.
  EXPECT_FALSE(h.gyroRotation(99 * kMs, 200 * kMs, q));
  ASSERT_TRUE(h.gyroRotation(100 * kMs, 300 * kMs, q));
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.5 * 0.2, 1e-12);
  // Wholly after the sample, too.
  ASSERT_TRUE(h.gyroRotation(400 * kMs, 500 * kMs, q));
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.5 * 0.1, 1e-12);
}

TEST(AttitudeHistory, NearestPicksTheClosestSample) {
  AttitudeHistory h;
  for (int i = 0; i < 5; ++i) h.push(sample(i * 10 * kMs));
  EXPECT_EQ(h.nearest(-100 * kMs)->t_ns, 0);
  EXPECT_EQ(h.nearest(12 * kMs)->t_ns, 10 * kMs);
  EXPECT_EQ(h.nearest(18 * kMs)->t_ns, 20 * kMs);
  EXPECT_EQ(h.nearest(1000 * kMs)->t_ns, 40 * kMs);
  // A tie: either neighbour.
  const std::int64_t tie = h.nearest(15 * kMs)->t_ns;
  EXPECT_TRUE(tie == 10 * kMs || tie == 20 * kMs);
}

TEST(AttitudeHistory, ConstantRateIntegratesToRateTimesDuration) {
  AttitudeHistory h;
  const Eigen::Vector3d rate(0.1, -0.2, 0.3);
  for (int i = 0; i <= 10; ++i) h.push(sample(i * 10 * kMs, rate));
  Eigen::Quaterniond q;
  // From between two samples to between two others: partial intervals at both ends.
  ASSERT_TRUE(h.gyroRotation(15 * kMs, 87 * kMs, q));
  const Eigen::Vector3d expected = rate * 0.072;
  const Eigen::Quaterniond q_expected(Eigen::AngleAxisd(expected.norm(), expected.normalized()));
  EXPECT_NEAR(q.angularDistance(q_expected), 0.0, 1e-12);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
}

TEST(AttitudeHistory, TrapezoidBetweenSamples) {
  AttitudeHistory h;
  h.push(sample(0, Eigen::Vector3d(0.0, 0.0, 0.0)));
  h.push(sample(100 * kMs, Eigen::Vector3d(0.0, 0.0, 2.0)));
  Eigen::Quaterniond q;
  ASSERT_TRUE(h.gyroRotation(0, 100 * kMs, q));
  // The mean of the two rates (1 rad/s) over 0.1 s.
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.1, 1e-12);
  // Beyond the newest sample: its rate (2 rad/s) held.
  ASSERT_TRUE(h.gyroRotation(0, 150 * kMs, q));
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.1 + 0.1, 1e-12);
}

TEST(AttitudeHistory, EmptyOrReversedIntervalIsIdentity) {
  AttitudeHistory h;
  for (int i = 0; i < 4; ++i) h.push(sample(i * 10 * kMs, Eigen::Vector3d(1.0, 0.0, 0.0)));
  Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);
  ASSERT_TRUE(h.gyroRotation(20 * kMs, 20 * kMs, q));
  EXPECT_TRUE(q.isApprox(Eigen::Quaterniond::Identity()));
  q = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
  ASSERT_TRUE(h.gyroRotation(30 * kMs, 10 * kMs, q));
  EXPECT_TRUE(q.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(AttitudeHistory, ZeroRateIsIdentity) {
  AttitudeHistory h;
  for (int i = 0; i < 3; ++i) h.push(sample(i * 10 * kMs));
  Eigen::Quaterniond q;
  ASSERT_TRUE(h.gyroRotation(0, 100 * kMs, q));
  EXPECT_EQ(q.coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

TEST(AttitudeHistory, FullRingKeepsTheNewestInTimeOrder) {
  AttitudeHistory h;
  const std::size_t extra = 10;
  for (std::size_t i = 0; i < AttitudeHistory::kCapacity + extra; ++i) {
    h.push(sample(static_cast<std::int64_t>(i) * 10 * kMs, Eigen::Vector3d(0.0, 0.0, 1.0)));
  }
  ASSERT_EQ(h.size(), AttitudeHistory::kCapacity);
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_EQ(h[i].t_ns, static_cast<std::int64_t>(i + extra) * 10 * kMs) << i;
  }
  const std::int64_t oldest = static_cast<std::int64_t>(extra) * 10 * kMs;
  // The overwritten samples are gone: no rotation from before the oldest kept.
  Eigen::Quaterniond q;
  EXPECT_FALSE(h.gyroRotation(oldest - 1, oldest + 50 * kMs, q));
  ASSERT_TRUE(h.gyroRotation(oldest, oldest + 50 * kMs, q));
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.05, 1e-12);
  // Across the ring's wrap (storage index 0 holds a newer sample than the last slot).
  const std::int64_t t_wrap = static_cast<std::int64_t>(AttitudeHistory::kCapacity) * 10 * kMs;
  ASSERT_TRUE(h.gyroRotation(t_wrap - 25 * kMs, t_wrap + 35 * kMs, q));
  EXPECT_NEAR(angleAbout(q, Eigen::Vector3d::UnitZ()), 0.06, 1e-12);
  EXPECT_EQ(h.nearest(0)->t_ns, oldest);
  EXPECT_EQ(h.nearest(t_wrap + 1 * kMs)->t_ns, t_wrap);
}

}  // namespace
}  // namespace ssl::tracking
