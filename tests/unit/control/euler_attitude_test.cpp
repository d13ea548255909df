// attitudeOf: ZYX Euler angles of body -> NED quaternions, the body rates, the time.
#include "control/euler_attitude.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ssl::control {
namespace {

Eigen::Quaterniond zyx(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

TEST(EulerAttitude, IdentityIsLevelNorth) {
  const Attitude a = attitudeOf(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 42);
  EXPECT_EQ(a.yaw_rad, 0.0);
  EXPECT_EQ(a.pitch_rad, 0.0);
  EXPECT_EQ(a.roll_rad, 0.0);
  EXPECT_EQ(a.t_ns, 42);
}

TEST(EulerAttitude, RecoversZyxAngles) {
  for (const double yaw : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
    for (const double pitch : {-1.2, -0.1, 0.0, 0.3, 1.4}) {
      for (const double roll : {-2.5, -0.2, 0.0, 0.7, 3.0}) {
        const Attitude a = attitudeOf(zyx(yaw, pitch, roll), Eigen::Vector3d::Zero(), 0);
        EXPECT_NEAR(a.yaw_rad, yaw, 1e-9) << yaw << " " << pitch << " " << roll;
        EXPECT_NEAR(a.pitch_rad, pitch, 1e-9);
        EXPECT_NEAR(a.roll_rad, roll, 1e-9);
      }
    }
  }
}

TEST(EulerAttitude, PitchAtTheVerticalStaysFinite) {
  // Rounding can put 2 (w y - z x) a hair above 1: clamped, not NaN.
  Eigen::Quaterniond q = zyx(0.0, std::numbers::pi / 2, 0.0);
  q.coeffs() *= 1.0 + 1e-12;
  const Attitude a = attitudeOf(q, Eigen::Vector3d::Zero(), 0);
  EXPECT_TRUE(std::isfinite(a.pitch_rad));
  EXPECT_NEAR(a.pitch_rad, std::numbers::pi / 2, 1e-5);
}

TEST(EulerAttitude, BodyRatesAreTheEulerRates) {
  const Attitude a = attitudeOf(zyx(0.3, 0.1, -0.1), Eigen::Vector3d(0.01, -0.02, 0.03), 7);
  EXPECT_EQ(a.roll_rate_rad_s, 0.01);
  EXPECT_EQ(a.pitch_rate_rad_s, -0.02);
  EXPECT_EQ(a.yaw_rate_rad_s, 0.03);
  EXPECT_EQ(a.t_ns, 7);
}

}  // namespace
}  // namespace ssl::control
