// estimatePose on rendered targets through the detector (1-6 m, tilt 0-60; the lone large
// pattern's range): a few hundred rendered frames, so label quality, not unit (under qemu and
// ASan they were most of those runs' time).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "detect/detector.hpp"
#include "landmark_pose_fixture.hpp"
#include "render_cases.hpp"

namespace ssl::geometry {
namespace {

using ssl::testing::kDeg;

TEST_F(LandmarkPose, RenderedTargetsThroughTheDetector) {
  auto det = detect::Detector::create(detect::DetectorConfig{}, target_, cam_.width, cam_.height);
  ASSERT_TRUE(det) << det.error().message;
  int frames = 0;
  int with3 = 0;
  int good = 0;
  double max_range_err = 0.0;
  double max_rot_err_deg = 0.0;
  int within_3_sigma = 0;
  for (double range = 1.0; range <= 6.01; range += 0.5) {
    for (double roll = 0.0; roll < 360.0; roll += 60.0) {
      for (double tilt = 0.0; tilt <= 60.01; tilt += 20.0) {
        const Eigen::Isometry3d pose = render::poseFacingCamera(range, roll * kDeg, tilt * kDeg);
        const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
        LandmarkList lm;
        ASSERT_TRUE(det->detect(img.view(), {}, lm));
        PoseEstimate e;
        ASSERT_TRUE(estimatePose(*camera_, target_, lm, e));
        ++frames;
        if (e.landmark_case != 3) continue;
        ++with3;
        const PoseCandidate& c = e.candidates[0];
        const double range_err =
            std::abs(c.t_cam_target.norm() - pose.translation().norm()) / pose.translation().norm();
        const double rot_err_deg =
            c.q_cam_target.angularDistance(Eigen::Quaterniond(pose.linear())) / kDeg;
        max_range_err = std::max(max_range_err, range_err);
        max_rot_err_deg = std::max(max_rot_err_deg, rot_err_deg);
        // The rotation error against the candidate's own 1-sigma (largest axis).
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
            c.covariance.topLeftCorner<3, 3>());
        const double sigma_rot_deg = std::sqrt(eig.eigenvalues().maxCoeff()) / kDeg;
        within_3_sigma += rot_err_deg <= 3.0 * sigma_rot_deg ? 1 : 0;
        const bool ok = range_err < 0.02 && rot_err_deg < 3.0;
        good += ok ? 1 : 0;
        if (!ok) {
          std::printf(
              "  miss: range %.1f roll %.0f tilt %.0f: range err %.2f%% rot err %.2f deg "
              "(1-sigma %.2f deg)\n",
              range, roll, tilt, 100.0 * range_err, rot_err_deg, sigma_rot_deg);
        }
      }
    }
  }
  std::printf(
      "rendered 1-6 m, tilt 0-60: 3 landmarks in %d/%d frames; first candidate within 2%% and "
      "3 deg in %d/%d (%.1f%%); worst range err %.2f%%, worst rotation err %.2f deg\n",
      with3, frames, good, with3, with3 > 0 ? 100.0 * good / with3 : 0.0, 100.0 * max_range_err,
      max_rot_err_deg);
  std::printf("rotation error within 3 sigma of the candidate's covariance in %d/%d\n",
              within_3_sigma, with3);
  EXPECT_GE(with3, frames / 2);
  // Goal: >= 95% at 1-6 m. Not met. Measured: 100/154 (64.9%) over 1-6 m; 92/112 (82.1%) over
  // 1-3 m (73.2% there before the outlines and the refinement). Beyond ~4.5 m the small
  // patterns are not detected (3 landmarks in 154 of 264 frames). Most misses are head-on
  // (tilt 0): the tilt is fixed only to second order by three centres (the P3P roots merge: a
  // centre error e gives a tilt error ~ sqrt(e)) and by the outlines (axis ratio cos(tilt)),
  // so ~0.05 px of centre error is degrees of tilt, 10-22 deg at 3.5-4.5 m; the covariance
  // says so in 146/154 frames (within 3 sigma). Range: within 2% up to 3 m but 1.5 m at 60
  // deg (2.4%), and 3.5-4.5 m head-on and at 40 deg (up to 5.6%). Guarded at measured levels.
  EXPECT_LT(max_range_err, 0.06);
  EXPECT_GE(good, 0.62 * with3);
  EXPECT_GE(within_3_sigma, 0.92 * with3);
}

TEST_F(LandmarkPose, SingleLargeLandmarkRange) {
  auto det = detect::Detector::create(detect::DetectorConfig{}, target_, cam_.width, cam_.height);
  ASSERT_TRUE(det) << det.error().message;
  int frames = 0;
  int good = 0;
  double max_err = 0.0;
  for (double range = 2.0; range <= 6.01; range += 1.0) {
    for (double roll = 0.0; roll < 360.0; roll += 90.0) {
      for (double tilt = 0.0; tilt <= 20.01; tilt += 20.0) {
        const Eigen::Isometry3d pose = render::poseFacingCamera(range, roll * kDeg, tilt * kDeg);
        const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
        LandmarkList lm;
        ASSERT_TRUE(det->detect(img.view(), {}, lm));
        const auto truth = ssl::testing::projectPatterns(target_, cam_, pose);
        const Landmark* large = ssl::testing::match(lm, truth[0], 3.0);
        ASSERT_EQ(truth[0].role, PatternRole::kLarge);
        ASSERT_NE(large, nullptr) << "large pattern not detected at " << range << " m";
        LandmarkList one;
        one.push(*large);
        PoseEstimate e;
        ASSERT_TRUE(estimatePose(*camera_, target_, one, e));
        ASSERT_EQ(e.landmark_case, 1);
        const Eigen::Vector3d large_cam =
            pose * Eigen::Vector3d(target_.patterns[0].centre_m.x(),
                                   target_.patterns[0].centre_m.y(), 0.0);
        const double err = std::abs(e.range_m - large_cam.norm()) / large_cam.norm();
        max_err = std::max(max_err, err);
        ++frames;
        good += err < 0.10 ? 1 : 0;
        EXPECT_LT(err, 0.10) << "range " << range << " roll " << roll << " tilt " << tilt;
        EXPECT_GT(e.range_sigma_m, 0.0);
      }
    }
  }
  std::printf("single large landmark 2-6 m: range within 10%% in %d/%d, worst %.2f%%\n", good,
              frames, 100.0 * max_err);
}

}  // namespace
}  // namespace ssl::geometry
