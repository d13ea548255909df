// motionBetween: the gyro's rotation, the AHRS solutions' without it, the translation sigmas.
#include "tracking/vehicle_motion.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>

namespace ssl::tracking {
namespace {

constexpr std::int64_t kMs = 1'000'000;

AttitudeSample sample(std::int64_t t_ns, double yaw_rad, double yaw_rate_rad_s) {
  AttitudeSample s;
  s.t_ns = t_ns;
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  s.rate_body_rad_s = Eigen::Vector3d(0.0, 0.0, yaw_rate_rad_s);
  return s;
}

TEST(VehicleMotion, EmptyHistoryIsNoRotationWithTheSolutionsSigma) {
  const AttitudeHistory h;
  const MotionDelta m = motionBetween(h, 100 * kMs, 150 * kMs, 0.3);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.05);
  EXPECT_EQ(m.q_prev_curr.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  EXPECT_DOUBLE_EQ(m.rotation_sigma_rad, 0.005 + 0.02 * 0.05);
  EXPECT_EQ(m.t_prev_curr_m, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(m.translation_sigma_m.x(), 0.3 * 0.05);
  EXPECT_DOUBLE_EQ(m.translation_sigma_m.y(), 0.3 * 0.05);
  EXPECT_DOUBLE_EQ(m.translation_sigma_m.z(), 0.5 * 0.3 * 0.05);
}

TEST(VehicleMotion, TimeGoingBackwardsIsZeroDt) {
  AttitudeHistory h;
  h.push(sample(0, 0.0, 1.0));
  const MotionDelta m = motionBetween(h, 200 * kMs, 100 * kMs, 0.3);
  EXPECT_EQ(m.dt_s, 0.0);
  EXPECT_TRUE(m.q_prev_curr.isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_DOUBLE_EQ(m.rotation_sigma_rad, 0.002);
  EXPECT_EQ(m.translation_sigma_m, Eigen::Vector3d::Zero());
}

TEST(VehicleMotion, GyroWhenTheHistoryReachesBackToT0) {
  AttitudeHistory h;
  // The solutions say nothing turned; the gyro says 1 rad/s about z: the gyro is used.
  for (int i = 0; i <= 10; ++i) h.push(sample(i * 10 * kMs, 0.0, 1.0));
  const MotionDelta m = motionBetween(h, 20 * kMs, 70 * kMs, 0.3);
  Eigen::Quaterniond q_gyro;
  ASSERT_TRUE(h.gyroRotation(20 * kMs, 70 * kMs, q_gyro));
  EXPECT_EQ(m.q_prev_curr.coeffs(), q_gyro.coeffs());
  EXPECT_NEAR(Eigen::AngleAxisd(m.q_prev_curr).angle(), 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(m.rotation_sigma_rad, 0.002 + 0.02 * 0.05);
}

TEST(VehicleMotion, SolutionsWhenTheHistoryStartsAfterT0) {
  AttitudeHistory h;
  // The gyro reads zero; the solutions turn by 0.1 rad between the samples nearest t0 and t1.
  h.push(sample(100 * kMs, 0.2, 0.0));
  h.push(sample(150 * kMs, 0.3, 0.0));
  const MotionDelta m = motionBetween(h, 90 * kMs, 148 * kMs, 0.3);
  const Eigen::AngleAxisd aa(m.q_prev_curr);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(m.rotation_sigma_rad, 0.005 + 0.02 * m.dt_s);
}

TEST(VehicleMotion, SolutionsAcrossTheWrapOfYaw) {
  AttitudeHistory h;
  h.push(sample(100 * kMs, std::numbers::pi - 0.05, 0.0));
  h.push(sample(150 * kMs, -std::numbers::pi + 0.05, 0.0));
  const MotionDelta m = motionBetween(h, 0, 150 * kMs, 0.0);
  const Eigen::AngleAxisd aa(m.q_prev_curr);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.1, 1e-12);
  EXPECT_EQ(m.translation_sigma_m, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace ssl::tracking
