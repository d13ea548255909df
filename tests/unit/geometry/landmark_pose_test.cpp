// estimatePose: P3P candidates ranked by radii, range from radii, ROI crops, mirrored input.
#include "geometry/landmark_pose.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "landmark_pose_fixture.hpp"
#include "render_cases.hpp"

namespace ssl::geometry {
namespace {

using ssl::testing::kDeg;

TEST_F(LandmarkPose, NoLandmarksIsCaseZero) {
  PoseEstimate e;
  ASSERT_TRUE(estimatePose(*camera_, target_, LandmarkList{}, e));
  EXPECT_EQ(e.landmark_case, 0);
  EXPECT_EQ(e.num_candidates, 0);
}

class LandmarkPoseModes : public LandmarkPose, public ::testing::WithParamInterface<bool> {};

TEST_P(LandmarkPoseModes, SyntheticTruePoseAlwaysAmongCandidates) {
  const bool refine = GetParam();
  const double rel_tol = refine ? kRefinedRelative : kExactRelative;
  int frames = 0;
  int first = 0;
  int found = 0;
  for (double range = 1.0; range <= 6.01; range += 0.5) {
    for (double roll = 0.0; roll < 360.0; roll += 30.0) {
      for (double tilt = 0.0; tilt <= 60.01; tilt += 10.0) {
        const Eigen::Isometry3d pose =
            render::poseFacingCamera(range, roll * kDeg, tilt * kDeg, 0.05, -0.03);
        PoseEstimate e;
        ASSERT_TRUE(estimatePose(*camera_, target_, synthetic(pose), e, PoseOptions{refine}));
        ASSERT_EQ(e.landmark_case, 3);
        const int rank = rankOf(e, pose, kExactRotationRad, rel_tol);
        ++frames;
        found += rank >= 0 ? 1 : 0;
        first += rank == 0 ? 1 : 0;
        EXPECT_GE(rank, 0) << "range " << range << " roll " << roll << " tilt " << tilt
                           << " closest: " << closest(e, pose);
      }
    }
  }
  std::printf(
      "%s: synthetic 1-6 m, tilt 0-60: true pose found %d/%d, ranked first %d/%d (%.1f%%)\n",
      refine ? "refined" : "raw P3P", found, frames, first, frames, 100.0 * first / frames);
  EXPECT_EQ(found, frames);
  EXPECT_GE(first, 0.95 * frames);
}

INSTANTIATE_TEST_SUITE_P(RawAndRefined, LandmarkPoseModes, ::testing::Bool());

TEST_F(LandmarkPose, HeadOnOutlinesRankTheTruePoseFirst) {
  // ranks[mode][0..7], ranks[mode][8] = not found; mode 0 raw P3P, 1 refined.
  std::array<std::array<int, 9>, 2> ranks{};
  int frames = 0;
  for (double range = 1.0; range <= 6.01; range += 0.5) {
    for (double roll = 0.0; roll < 360.0; roll += 20.0) {
      for (double tilt = 0.0; tilt <= 5.01; tilt += 1.0) {
        const Eigen::Isometry3d pose = render::poseFacingCamera(range, roll * kDeg, tilt * kDeg);
        for (int mode = 0; mode < 2; ++mode) {
          PoseEstimate e;
          ASSERT_TRUE(estimatePose(*camera_, target_, synthetic(pose), e, PoseOptions{mode == 1}));
          const int rank =
              rankOf(e, pose, kExactRotationRad, mode == 1 ? kRefinedRelative : kExactRelative);
          ++ranks[static_cast<std::size_t>(mode)][static_cast<std::size_t>(rank < 0 ? 8 : rank)];
        }
        ++frames;
      }
    }
  }
  for (int mode = 0; mode < 2; ++mode) {
    const auto& r = ranks[static_cast<std::size_t>(mode)];
    std::printf("head-on (tilt 0-5 deg), %s: ranks of the true pose over %d frames:",
                mode == 1 ? "refined" : "raw P3P", frames);
    for (std::size_t i = 0; i < 8; ++i) std::printf(" #%zu: %d", i + 1, r[i]);
    std::printf(" missing: %d\n", r[8]);
  }
  // Raw P3P loses the true pose within ~1 degree of head-on, where its two roots tilted
  // either way merge (from float centres the one returned can be >1e-3 rad off); the
  // refinement, which adds the outlines, brings it back every time.
  EXPECT_EQ(ranks[1][8], 0);
  EXPECT_GE(ranks[1][0], 0.90 * frames);
}

TEST_F(LandmarkPose, TwoLandmarksRange) {
  for (double range = 1.0; range <= 6.01; range += 1.0) {
    const Eigen::Isometry3d pose = render::poseFacingCamera(range, 0.3, 10.0 * kDeg);
    LandmarkList all = synthetic(pose);
    LandmarkList two;
    two.push(all[0]);
    two.push(all[1]);
    PoseEstimate e;
    ASSERT_TRUE(estimatePose(*camera_, target_, two, e));
    EXPECT_EQ(e.landmark_case, 2);
    EXPECT_NEAR(e.range_m, range, 0.05 * range);
    EXPECT_GT(e.range_sigma_m, 0.0);
  }
}

// Two landmarks with their outlines give full poses: with exact outlines the true pose is
// among the candidates for every pair (large + small, small + small) at 1-6 m, tilt 0-75.
TEST_F(LandmarkPose, TwoLandmarksGiveFullPoseCandidates) {
  int frames = 0;
  int found = 0;
  int first = 0;
  for (double range = 1.0; range <= 6.01; range += 1.0) {
    for (double roll = 0.0; roll < 360.0; roll += 45.0) {
      for (double tilt = 0.0; tilt <= 75.01; tilt += 15.0) {
        const Eigen::Isometry3d pose =
            render::poseFacingCamera(range, roll * kDeg, tilt * kDeg, 0.05, -0.03);
        const LandmarkList all = synthetic(pose);
        for (const auto& [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
          LandmarkList two;
          two.push(all[i]);
          two.push(all[j]);
          PoseEstimate e;
          ASSERT_TRUE(estimatePose(*camera_, target_, two, e));
          ASSERT_EQ(e.landmark_case, 2);
          ASSERT_GE(e.num_candidates, 1) << "range " << range << " tilt " << tilt;
          // To 5e-3 (rad, relative): the refinement's outline model is linearised at the
          // centres, off by up to ~(R / depth)^2 at 1 m, and two patterns leave it less to
          // average than three (measured: up to 2.7e-3 rad and 3.6e-3 of the range at 1 m).
          const int rank = rankOf(e, pose, 5e-3, 5e-3);
          ++frames;
          found += rank >= 0 ? 1 : 0;
          first += rank == 0 ? 1 : 0;
          EXPECT_GE(rank, 0) << "range " << range << " roll " << roll << " tilt " << tilt
                             << " pair " << i << j << " closest: " << closest(e, pose);
        }
      }
    }
  }
  std::printf(
      "two landmarks, exact outlines, 1-6 m, tilt 0-75: true pose among the candidates "
      "%d/%d, first %d/%d\n",
      found, frames, first, frames);
  EXPECT_EQ(found, frames);
}

// Without outlines (minor axis not measured) case 2 stays range and bearing only.
TEST_F(LandmarkPose, TwoLandmarksWithoutOutlinesHaveNoCandidates) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(2.0, 0.3, 30.0 * kDeg);
  LandmarkList all = synthetic(pose);
  LandmarkList two;
  two.push(all[0]);
  two.push(all[1]);
  two[1].minor_px = 0.0F;
  PoseEstimate e;
  ASSERT_TRUE(estimatePose(*camera_, target_, two, e));
  EXPECT_EQ(e.landmark_case, 2);
  EXPECT_EQ(e.num_candidates, 0);
}

// One landmark with its outline: the circle pose, one of whose sections is the truth.
TEST_F(LandmarkPose, OneLandmarkGivesItsCirclePose) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(3.0, 0.5, 45.0 * kDeg);
  LandmarkList one;
  one.push(synthetic(pose)[0]);
  PoseEstimate e;
  ASSERT_TRUE(estimatePose(*camera_, target_, one, e));
  ASSERT_EQ(e.landmark_case, 1);
  ASSERT_EQ(e.circle.count, 2);
  EXPECT_EQ(e.circle_role, PatternRole::kLarge);
  double best = 1e9;
  for (int k = 0; k < e.circle.count; ++k) {
    best = std::min(
        best, std::acos(std::clamp(e.circle.solutions[static_cast<std::size_t>(k)].normal_cam.dot(
                                       pose.linear().col(2)),
                                   -1.0, 1.0)));
  }
  // The synthetic landmark's outline is centred on the projected centre, not the ellipse's own
  // centre: a little off the exact cone.
  EXPECT_LT(best, 1.0 * kDeg);
}

TEST_F(LandmarkPose, RoiCropGivesTheSamePose) {
  constexpr int kX0 = 120;
  constexpr int kY0 = 90;
  const CameraModel roi_camera = camera_->shifted(kX0, kY0);
  for (double range = 1.0; range <= 6.01; range += 1.0) {
    for (double tilt = 0.0; tilt <= 60.01; tilt += 30.0) {
      const Eigen::Isometry3d pose = render::poseFacingCamera(range, 0.7, tilt * kDeg, 0.1, 0.05);
      PoseEstimate full;
      PoseEstimate crop;
      ASSERT_TRUE(estimatePose(*camera_, target_, synthetic(pose), full));
      ASSERT_TRUE(estimatePose(roi_camera, target_, synthetic(pose, kX0, kY0), crop));
      ASSERT_EQ(full.landmark_case, 3);
      ASSERT_EQ(crop.num_candidates, full.num_candidates);
      const PoseCandidate& a = full.candidates[0];
      const PoseCandidate& b = crop.candidates[0];
      EXPECT_LT(a.q_cam_target.angularDistance(b.q_cam_target), 1e-6);
      EXPECT_LT((a.t_cam_target - b.t_cam_target).norm(), 1e-6 * a.t_cam_target.norm());
    }
  }
}

// The whole chain on real pixels: a crop of the frame (as a camera's hardware ROI or a cropped
// recording delivers it) with the camera model shifted to it, and detection in ROIs of the
// full frame, give the pose of the full frame. A principal point left unshifted would move
// the bearing by the crop offset (here ~20 degrees) and fail this by far.
TEST_F(LandmarkPose, DetectorOnCropsAndRoisGivesTheFullFramePose) {
  auto det = detect::Detector::create(detect::DetectorConfig{}, target_, cam_.width, cam_.height);
  ASSERT_TRUE(det) << det.error().message;
  constexpr int kX0 = 160;
  constexpr int kY0 = 100;
  const CameraModel crop_camera = camera_->shifted(kX0, kY0);
  int compared = 0;
  double worst_rot_deg = 0.0;
  double worst_rel = 0.0;
  for (double range = 1.5; range <= 3.01; range += 0.5) {
    for (double tilt = 20.0; tilt <= 40.01; tilt += 20.0) {
      const Eigen::Isometry3d pose = render::poseFacingCamera(range, 0.4, tilt * kDeg, 0.05, 0.03);
      const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
      LandmarkList full_lm;
      ASSERT_TRUE(det->detect(img.view(), {}, full_lm));
      PoseEstimate full;
      ASSERT_TRUE(estimatePose(*camera_, target_, full_lm, full));
      if (full.landmark_case != 3) continue;
      // The crop: 320x280 around the target (all three patterns inside).
      LandmarkList crop_lm;
      ASSERT_TRUE(det->detect(img.view().sub(kX0, kY0, 320, 280), {}, crop_lm));
      PoseEstimate crop;
      ASSERT_TRUE(estimatePose(crop_camera, target_, crop_lm, crop));
      // ROIs of the full frame around each landmark found.
      std::array<Rect, 3> rois{};
      int n = 0;
      for (const Landmark& l : full_lm) {
        if (n == 3 || l.role == LandmarkRole::kUnknown) continue;
        const int half = static_cast<int>(2.0F * l.radius_px) + 20;
        rois[static_cast<std::size_t>(n++)] =
            Rect{static_cast<int>(l.x) - half, static_cast<int>(l.y) - half, 2 * half, 2 * half};
      }
      LandmarkList roi_lm;
      ASSERT_TRUE(det->detect(img.view(), std::span<const Rect>(rois.data(), n), roi_lm));
      PoseEstimate roi;
      ASSERT_TRUE(estimatePose(*camera_, target_, roi_lm, roi));
      for (const PoseEstimate* other : {&crop, &roi}) {
        ASSERT_EQ(other->landmark_case, 3) << "range " << range << " tilt " << tilt;
        const PoseCandidate& a = full.candidates[0];
        const PoseCandidate& b = other->candidates[0];
        const double rot_deg = a.q_cam_target.angularDistance(b.q_cam_target) / kDeg;
        const double rel = (a.t_cam_target - b.t_cam_target).norm() / a.t_cam_target.norm();
        worst_rot_deg = std::max(worst_rot_deg, rot_deg);
        worst_rel = std::max(worst_rel, rel);
        EXPECT_LT(rot_deg, 0.01) << "range " << range << " tilt " << tilt;
        EXPECT_LT(rel, 1e-4) << "range " << range << " tilt " << tilt;
        ++compared;
      }
    }
  }
  std::printf(
      "crop and ROI vs full frame, %d comparisons: worst rotation %.4f deg, worst "
      "translation %.5f of range\n",
      compared, worst_rot_deg, worst_rel);
  EXPECT_GE(compared, 12);
}

TEST_F(LandmarkPose, MirroredAssignmentIsRejected) {
  // The mirrored pose: the true one turned 180 deg about the target's in-plane symmetry axis
  // (through the large pattern and the origin); it reprojects the centres perfectly too.
  const Eigen::Vector2d axis2 = target_.patterns[0].centre_m.normalized();
  const Eigen::Vector3d axis(axis2.x(), axis2.y(), 0.0);
  int mirrored_seen = 0;
  for (double range = 1.0; range <= 6.01; range += 1.0) {
    for (double roll = 0.0; roll < 360.0; roll += 45.0) {
      for (double tilt = 0.0; tilt <= 60.01; tilt += 15.0) {
        const Eigen::Isometry3d pose =
            render::poseFacingCamera(range, roll * kDeg, tilt * kDeg, 0.05, 0.0);
        LandmarkList lm = synthetic(pose);
        // The two small landmarks trade places (and outlines) but keep their scores, so the
        // stronger one now sits where the other pattern is.
        std::swap(lm[1].x, lm[2].x);
        std::swap(lm[1].y, lm[2].y);
        std::swap(lm[1].radius_px, lm[2].radius_px);
        std::swap(lm[1].minor_px, lm[2].minor_px);
        std::swap(lm[1].axis_angle_rad, lm[2].axis_angle_rad);
        PoseEstimate e;
        ASSERT_TRUE(estimatePose(*camera_, target_, lm, e));
        ASSERT_EQ(e.landmark_case, 3);
        const Eigen::Quaterniond q_mirror(pose.linear() *
                                          Eigen::AngleAxisd(std::numbers::pi, axis));
        for (int i = 0; i < e.num_candidates; ++i) {
          const PoseCandidate& c = e.candidates[static_cast<std::size_t>(i)];
          EXPECT_GT((c.q_cam_target * Eigen::Vector3d::UnitZ()).dot(c.t_cam_target), 0.0);
          if (c.q_cam_target.angularDistance(q_mirror) < 1e-3) ++mirrored_seen;
        }
        // Both assignments are tried, so the true pose is still found.
        EXPECT_GE(rankOf(e, pose, kExactRotationRad, kRefinedRelative), 0);
      }
    }
  }
  EXPECT_EQ(mirrored_seen, 0);
}

}  // namespace
}  // namespace ssl::geometry
