// The LandmarkPose fixture: the A3 target, the renderer's camera, exact landmarks of a pose,
// and the rank of the true pose among estimatePose's candidates (landmark_pose_test.cpp and
// landmark_pose_rendered_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "geometry/landmark_pose.hpp"
#include "render_cases.hpp"

namespace ssl::geometry {

// "Exact" tolerances. Landmark stores its centre as float (ulp ~3e-5 px at 300 px), and at
// exactly head-on the two P3P roots tilted either way merge (a double root), so the tilt is
// only good to ~sqrt(rounding): measured up to 2.5e-4 rad at 6 m from float rounding alone.
// 1e-6 is not reachable from float landmarks; 1e-3 rad (0.06 deg) and 1e-5 relative are, and
// are still far below the separation of distinct P3P roots away from head-on.
constexpr double kExactRotationRad = 1e-3;
constexpr double kExactRelative = 1e-5;
// After refinement: the outline model is the projection linearised at each centre, whose
// second-order error, ~(R / depth)^2 ~ 1e-3 of the outline at 1 m, moves exact data's optimum
// by up to ~4e-4 of the range (measured). 1e-3 still separates distinct roots by far.
constexpr double kRefinedRelative = 1e-3;
constexpr PoseOptions kRaw{.refine = false};

class LandmarkPose : public ::testing::Test {
 protected:
  void SetUp() override {
    const CameraIntrinsics in{cam_.width, cam_.height, cam_.fx, cam_.fy, cam_.cx, cam_.cy};
    auto c = CameraModel::create(in, DistortionModel::kNone, {});
    ASSERT_TRUE(c) << c.error().message;
    camera_.emplace(*c);
  }

  // Exact landmarks of the three patterns (pattern order), radius = truth.
  LandmarkList synthetic(const Eigen::Isometry3d& pose, double dx = 0.0, double dy = 0.0) const {
    LandmarkList lm;
    for (const ssl::testing::Truth& t : ssl::testing::projectPatterns(target_, cam_, pose)) {
      Landmark l;
      // Rounded to float first, then shifted: the shift of a float by a whole pixel towards 0
      // is exact, so a cropped list holds exactly the same landmarks.
      l.x = static_cast<float>(t.u) - static_cast<float>(dx);
      l.y = static_cast<float>(t.v) - static_cast<float>(dy);
      l.radius_px = static_cast<float>(t.major_px);
      l.minor_px = static_cast<float>(t.minor_px);
      l.axis_angle_rad = static_cast<float>(t.axis_angle_rad);
      l.score = t.role == PatternRole::kLarge ? 0.9F : 0.8F;
      l.role = ssl::testing::expectedRole(t.role);
      lm.push(l);
    }
    return lm;
  }

  // Rank (0-based) of the first candidate matching the pose, or -1.
  static int rankOf(const PoseEstimate& e, const Eigen::Isometry3d& pose, double rot_tol_rad,
                    double rel_tol) {
    const Eigen::Quaterniond q_true(pose.linear());
    for (int i = 0; i < e.num_candidates; ++i) {
      const PoseCandidate& c = e.candidates[static_cast<std::size_t>(i)];
      const double rot = c.q_cam_target.angularDistance(q_true);
      const double dt = (c.t_cam_target - pose.translation()).norm();
      if (rot < rot_tol_rad && dt < rel_tol * pose.translation().norm()) return i;
    }
    return -1;
  }

  // The closest candidate's rotation (rad) and relative translation errors, for messages.
  static std::string closest(const PoseEstimate& e, const Eigen::Isometry3d& pose) {
    double best_rot = 1e9;
    double best_t = 1e9;
    for (int i = 0; i < e.num_candidates; ++i) {
      const PoseCandidate& c = e.candidates[static_cast<std::size_t>(i)];
      const double rot = c.q_cam_target.angularDistance(Eigen::Quaterniond(pose.linear()));
      if (rot < best_rot) {
        best_rot = rot;
        best_t = (c.t_cam_target - pose.translation()).norm() / pose.translation().norm();
      }
    }
    return "rot " + std::to_string(best_rot) + " rad, t " + std::to_string(best_t) + " of " +
           std::to_string(e.num_candidates);
  }

  TargetGeometry target_ = TargetGeometry::defaultA3();
  render::PinholeIntrinsics cam_{};
  std::optional<CameraModel> camera_;
};

}  // namespace ssl::geometry
