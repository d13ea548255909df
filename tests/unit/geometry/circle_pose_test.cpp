// circlePoses: one pattern's centre and plane from exact outlines (through the detector:
// tests/quality/circle_pose_quality_test.cpp).
#include "geometry/circle_pose.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "geometry/outline_ellipse.hpp"
#include "render_cases.hpp"

namespace ssl::geometry {
namespace {

using ssl::testing::kDeg;

class CirclePoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const CameraIntrinsics in{cam_.width, cam_.height, cam_.fx, cam_.fy, cam_.cx, cam_.cy};
    auto c = CameraModel::create(in, DistortionModel::kNone, {});
    ASSERT_TRUE(c) << c.error().message;
    camera_.emplace(*c);
  }

  // The exact landmark of pattern i (its outline the projected circle's conic).
  Landmark exactLandmark(const Eigen::Isometry3d& pose, std::size_t i) const {
    const ssl::testing::Truth t = ssl::testing::projectPatterns(target_, cam_, pose)[i];
    Landmark l;
    l.x = static_cast<float>(t.ellipse_u);
    l.y = static_cast<float>(t.ellipse_v);
    l.radius_px = static_cast<float>(t.major_px);
    l.minor_px = static_cast<float>(t.minor_px);
    l.axis_angle_rad = static_cast<float>(t.axis_angle_rad);
    l.role = ssl::testing::expectedRole(t.role);
    l.score = 0.9F;
    return l;
  }

  // The true centre of pattern i and the target's +z, in the camera frame.
  Eigen::Vector3d trueCentre(const Eigen::Isometry3d& pose, std::size_t i) const {
    const Pattern& p = target_.patterns[i];
    return pose * Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0.0);
  }
  static Eigen::Vector3d trueNormal(const Eigen::Isometry3d& pose) { return pose.linear().col(2); }

  // The solution nearest the truth: its normal's angle (rad) and centre error (m).
  static std::pair<double, double> bestError(const CirclePoses& c, const Eigen::Vector3d& centre,
                                             const Eigen::Vector3d& normal) {
    double best_angle = 1e9;
    double best_d = 1e9;
    for (int k = 0; k < c.count; ++k) {
      const CirclePose& s = c.solutions[static_cast<std::size_t>(k)];
      const double a = std::acos(std::clamp(s.normal_cam.dot(normal), -1.0, 1.0));
      if (a < best_angle) {
        best_angle = a;
        best_d = (s.centre_cam - centre).norm();
      }
    }
    return {best_angle, best_d};
  }

  TargetGeometry target_ = TargetGeometry::defaultA3();
  render::PinholeIntrinsics cam_{};
  std::optional<CameraModel> camera_;
};

// With the exact outline one solution is the truth, at every tilt up to 80 degrees, near and
// far, on and off the optical axis, and the other is its reflection about the line of sight.
TEST_F(CirclePoseTest, ExactOutlineGivesTheTruePoseAmongTwo) {
  int cases = 0;
  double worst_angle = 0.0;
  double worst_rel = 0.0;
  for (const double range : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    for (const double tilt : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 80.0}) {
      for (const double roll : {0.0, 50.0, 130.0, 250.0}) {
        const Eigen::Isometry3d pose =
            render::poseFacingCamera(range, roll * kDeg, tilt * kDeg, 0.04 * range, -0.02 * range);
        for (std::size_t i = 0; i < 3; ++i) {
          CirclePoses c;
          ASSERT_TRUE(
              circlePoses(*camera_, exactLandmark(pose, i), target_.patterns[i].radius_m, c))
              << "range " << range << " tilt " << tilt;
          const Eigen::Vector3d centre = trueCentre(pose, i);
          const auto [angle, d] = bestError(c, centre, trueNormal(pose));
          worst_angle = std::max(worst_angle, angle);
          worst_rel = std::max(worst_rel, d / centre.norm());
          EXPECT_LT(angle, 0.2 * kDeg)
              << "range " << range << " tilt " << tilt << " roll " << roll << " pattern " << i;
          EXPECT_LT(d, 2e-3 * centre.norm()) << "range " << range << " tilt " << tilt;
          // Each solution explains the outline: the circle it describes projects onto it. To
          // 3%: predictOutline linearises the projection at the centre and centres the outline
          // on the projected centre, off by up to 2.4% at 0.5 m and 80 degrees (measured).
          const Landmark l = exactLandmark(pose, i);
          for (int k = 0; k < c.count; ++k) {
            const CirclePose& s = c.solutions[static_cast<std::size_t>(k)];
            Eigen::Matrix3d R;
            R.col(2) = s.normal_cam;
            R.col(0) = s.normal_cam.unitOrthogonal();
            R.col(1) = R.col(2).cross(R.col(0));
            const auto ell = predictOutline(*camera_, R, s.centre_cam, Eigen::Vector3d::Zero(),
                                            target_.patterns[i].radius_m);
            ASSERT_TRUE(ell);
            EXPECT_LT(outlineError(l, *ell), 0.03) << "range " << range << " tilt " << tilt;
          }
          for (int k = 0; k < c.count; ++k) {
            const CirclePose& s = c.solutions[static_cast<std::size_t>(k)];
            EXPECT_GT(s.normal_cam.dot(s.centre_cam), 0.0) << "the normal points into the sheet";
            EXPECT_NEAR(s.normal_cam.norm(), 1.0, 1e-9);
          }
          ++cases;
        }
      }
    }
  }
  std::printf(
      "exact outlines, %d patterns, 0.5-8 m, tilt 0-80: worst normal %.4f deg, "
      "worst centre %.4f%% of range\n",
      cases, worst_angle / kDeg, 100.0 * worst_rel);
}

// Head-on the two sections coincide: one solution, the normal along the line of sight.
TEST_F(CirclePoseTest, HeadOnGivesOneSolution) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(2.0);
  // The large pattern of the default target is off the optical axis; a circle on the axis
  // seen head-on has a round outline.
  Landmark l;
  l.x = static_cast<float>(cam_.cx);
  l.y = static_cast<float>(cam_.cy);
  l.radius_px = 40.0F;
  l.minor_px = 40.0F;
  CirclePoses c;
  ASSERT_TRUE(circlePoses(*camera_, l, 0.1, c));
  EXPECT_EQ(c.count, 1);
  EXPECT_NEAR(c.solutions[0].normal_cam.z(), 1.0, 1e-9);
  EXPECT_NEAR(c.solutions[0].centre_cam.z(), 0.1 * cam_.fx / 40.0, 1e-3);
  (void)pose;
}

// The ellipse's centre is not the circle's: the circle pose's centre projects onto the true
// centre where the outline's centre is off by up to a pixel.
TEST_F(CirclePoseTest, RemovesThePerspectiveBiasOfTheCentre) {
  double worst_ellipse_px = 0.0;
  double worst_pose_px = 0.0;
  for (const double range : {0.5, 1.0, 2.0}) {
    for (const double tilt : {30.0, 60.0, 75.0}) {
      const Eigen::Isometry3d pose = render::poseFacingCamera(range, 0.4, tilt * kDeg);
      const Eigen::Vector3d centre = trueCentre(pose, 0);
      const Eigen::Vector2d truth = *camera_->project(centre);
      // The outline's centre: the centre of the exact conic, not the projected centre.
      const ssl::testing::Truth ell = ssl::testing::projectPatterns(target_, cam_, pose)[0];
      const Landmark l = exactLandmark(pose, 0);
      CirclePoses c;
      ASSERT_TRUE(circlePoses(*camera_, l, target_.patterns[0].radius_m, c));
      const auto [angle, d] = bestError(c, centre, trueNormal(pose));
      (void)angle;
      (void)d;
      double best_px = 1e9;
      for (int k = 0; k < c.count; ++k) {
        const auto p = camera_->project(c.solutions[static_cast<std::size_t>(k)].centre_cam);
        ASSERT_TRUE(p);
        best_px = std::min(best_px, (*p - truth).norm());
      }
      worst_ellipse_px = std::max(worst_ellipse_px,
                                  (Eigen::Vector2d(ell.ellipse_u, ell.ellipse_v) - truth).norm());
      worst_pose_px = std::max(worst_pose_px, best_px);
      EXPECT_LT(best_px, 0.05) << "range " << range << " tilt " << tilt;
    }
  }
  std::printf(
      "centre bias 0.5-2 m, tilt 30-75: ellipse centre up to %.3f px off, "
      "circle pose's centre up to %.4f px\n",
      worst_ellipse_px, worst_pose_px);
  EXPECT_GT(worst_ellipse_px, 10.0 * worst_pose_px) << "the bias is there to remove";
}

TEST_F(CirclePoseTest, RefusesAnOutlineWithoutMinorAxis) {
  Landmark l;
  l.x = 300.0F;
  l.y = 200.0F;
  l.radius_px = 30.0F;
  CirclePoses c;
  const Status s = circlePoses(*camera_, l, 0.1, c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("outline"), std::string::npos) << s.error().message;
  EXPECT_EQ(c.count, 0);
}

}  // namespace
}  // namespace ssl::geometry
