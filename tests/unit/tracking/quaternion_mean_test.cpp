// QuaternionMean: Markley's average against rotations whose mean is known.
#include "tracking/quaternion_mean.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace ssl::tracking {
namespace {

Eigen::Quaterniond rot(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

TEST(QuaternionMean, EmptyIsIdentityWithZeroConcentration) {
  const QuaternionMean m;
  double c = -1.0;
  EXPECT_TRUE(m.mean(&c).isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_EQ(c, 0.0);
}

TEST(QuaternionMean, SymmetricPairAveragesToTheMiddleWhateverTheSigns) {
  const Eigen::Quaterniond base = rot(1.0, {1, 2, 3});
  const Eigen::Vector3d axis(0, 0, 1);
  QuaternionMean m;
  m.add(base * rot(0.4, axis), 1.0);
  Eigen::Quaterniond flipped = base * rot(-0.4, axis);
  flipped.coeffs() = -flipped.coeffs();  // the same rotation, other hemisphere
  m.add(flipped, 1.0);
  double c = 0.0;
  const Eigen::Quaterniond mean = m.mean(&c);
  EXPECT_LT(mean.angularDistance(base), 1e-12);
  EXPECT_GE(mean.w(), 0.0);
  EXPECT_NEAR(c, std::cos(0.2) * std::cos(0.2), 1e-12);  // E[cos^2(a/2)], a = 0.4
  // The naive average of the components would have cancelled to nearly nothing.
  const Eigen::Vector4d naive = 0.5 * ((base * rot(0.4, axis)).coeffs() + flipped.coeffs());
  EXPECT_LT(naive.norm(), 0.25);
}

TEST(QuaternionMean, WeightsPullTowardsTheHeavierRotation) {
  const Eigen::Vector3d axis(0, 1, 0);
  QuaternionMean m;
  m.add(rot(0.0, axis), 3.0);
  m.add(rot(0.8, axis), 1.0);
  const Eigen::Quaterniond mean = m.mean();
  const Eigen::AngleAxisd aa(mean);
  // About one axis, M's leading eigenvector makes the angle phi with the identity, where
  // tan(2 phi) = sum w sin(a) / sum w cos(a); phi is the mean's half-angle, so its angle is
  // atan2(sum w sin a, sum w cos a).
  const double expected = std::atan2(std::sin(0.8), 3.0 + std::cos(0.8));
  EXPECT_NEAR(aa.angle() * aa.axis().dot(axis), expected, 1e-12);
  EXPECT_NEAR(m.totalWeight(), 4.0, 0.0);
}

TEST(QuaternionMean, TightCloudMatchesTheSmallAngleMean) {
  const Eigen::Quaterniond base = rot(2.0, {-1, 0.5, 0.2});
  QuaternionMean m;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const std::array<Eigen::Vector3d, 4> d{Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.02, 0),
                                         Eigen::Vector3d(0, 0, -0.015),
                                         Eigen::Vector3d(-0.005, 0.01, 0.0)};
  for (const auto& v : d) {
    m.add(base * rot(v.norm(), v), 1.0);
    sum += v;
  }
  const Eigen::Quaterniond expected = base * rot((sum / 4).norm(), sum);
  EXPECT_LT(m.mean().angularDistance(expected), 1e-4);  // second order in the spread
}

}  // namespace
}  // namespace ssl::tracking
