// faceNormalOf: the sign and frame of the face normal on known geometry, its sigma from the
// covariance, and the filter's normal against the truth of a synthetic sequence.
#include "tracking/face_normal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::kDeg;

// A target straight ahead of the vehicle, facing it: target z (into the sheet) = vehicle x.
TrackEstimate facingEstimate() {
  Eigen::Matrix3d R;                    // columns: target x, y, z in vehicle coordinates
  R.col(0) = Eigen::Vector3d(0, 1, 0);  // right on the sheet = vehicle right
  R.col(1) = Eigen::Vector3d(0, 0, 1);  // down on the sheet = vehicle down
  R.col(2) = Eigen::Vector3d(1, 0, 0);  // into the sheet = forward
  TrackEstimate e;
  e.status = TrackStatus::kTracking;
  e.q_vehicle_target = Eigen::Quaterniond(R);
  e.t_vehicle_target_m = Eigen::Vector3d(3.0, 0.0, 0.0);
  return e;
}

TEST(FaceNormal, PointsFromTheFaceTowardsTheVehicleThatSeesIt) {
  const FaceNormal f = faceNormalOf(facingEstimate());
  EXPECT_NEAR((f.n_vehicle - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(f.sigma_rad, 0.0);
  // The face turned 20 degrees about the vertical (its z towards the vehicle's right-forward):
  // it looks to the vehicle's front-left, so the normal has a negative y, and a point one
  // metre out along it (target frame (0, 0, -1): in front of the printed side) is the target
  // centre plus the normal.
  TrackEstimate e = facingEstimate();
  e.q_vehicle_target = Eigen::Quaterniond(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitZ())) *
                       e.q_vehicle_target;
  const FaceNormal g = faceNormalOf(e);
  EXPECT_NEAR(g.n_vehicle.x(), -std::cos(20 * kDeg), 1e-12);
  EXPECT_NEAR(g.n_vehicle.y(), -std::sin(20 * kDeg), 1e-12);
  EXPECT_NEAR(g.n_vehicle.z(), 0.0, 1e-12);
  const Eigen::Vector3d out_front =
      e.q_vehicle_target * Eigen::Vector3d(0, 0, -1) + e.t_vehicle_target_m;
  EXPECT_NEAR((out_front - (e.t_vehicle_target_m + g.n_vehicle)).norm(), 0.0, 1e-12);
}

TEST(FaceNormal, SigmaIsTheTiltPartOfTheRotationCovariance) {
  TrackEstimate e = facingEstimate();
  e.covariance(3, 3) = 0.03 * 0.03;  // about the target's x: tilts the normal
  e.covariance(4, 4) = 0.04 * 0.04;  // about its y: tilts it
  e.covariance(5, 5) = 1.0;          // about its z, the normal itself: does not
  e.covariance(0, 0) = 5.0;          // position: not the normal's business
  EXPECT_NEAR(faceNormalOf(e).sigma_rad, 0.05, 1e-12);
}

TEST(FaceNormal, NoTargetNoNormal) {
  for (const TrackStatus s : {TrackStatus::kNoTarget, TrackStatus::kLost}) {
    TrackEstimate e = facingEstimate();
    e.status = s;
    const FaceNormal f = faceNormalOf(e);
    EXPECT_TRUE(std::isinf(f.sigma_rad));
    EXPECT_EQ(f.n_vehicle, Eigen::Vector3d::Zero());
  }
  TrackEstimate e = facingEstimate();
  e.covariance(3, 3) = std::nan("");
  EXPECT_TRUE(std::isinf(faceNormalOf(e).sigma_rad));
}

// The filter's estimate on a synthetic sequence: a vehicle 3 m from a target whose face is
// turned 25 degrees about the vertical (it looks to the vehicle's front-left). The normal is the
// truth's within a few degrees, on the right side (towards the camera), and its sigma is finite.
TEST(FaceNormal, FilterEstimateMatchesTheTruth) {
  testing::Scene scene(TrackerConfig{}, testing::DetectionModel{}, 7);
  const auto vehicle = [](double) { return testing::vehiclePose({0.0, 0.0, 2.0}, 0.0); };
  const auto target = [](double) { return testing::targetPose({3.0, 0.0, 2.0}, 0.0, 25.0 * kDeg); };
  (void)scene.run(4.0, 10.0, vehicle, target, [](double) { return true; });
  const TrackEstimate e = scene.filter().estimate();
  ASSERT_EQ(e.status, TrackStatus::kTracking);
  const Eigen::Vector3d truth =
      (vehicle(0).inverse() * target(0)).linear() * Eigen::Vector3d(0, 0, -1);
  const FaceNormal f = faceNormalOf(e);
  const double error_rad = std::acos(std::clamp(f.n_vehicle.dot(truth), -1.0, 1.0));
  std::printf("[face_normal] error %.2f deg, sigma %.2f deg\n", error_rad / kDeg,
              f.sigma_rad / kDeg);
  EXPECT_LT(error_rad, 5.0 * kDeg);
  EXPECT_LT(f.n_vehicle.y(), -0.2);  // looks to the vehicle's left, as the truth does
  EXPECT_LT(f.n_vehicle.dot(e.t_vehicle_target_m), 0.0);  // towards the camera
  EXPECT_TRUE(std::isfinite(f.sigma_rad));
  EXPECT_LT(f.sigma_rad, 10.0 * kDeg);
}

}  // namespace
}  // namespace ssl::tracking
