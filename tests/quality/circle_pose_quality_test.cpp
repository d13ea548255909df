// circlePoses through the detector on rendered targets: how good a detected outline's plane
// is, and the outline shape error the tracker's outline_sigma is chosen from (label quality:
// ~25 s of rendering, kept out of the sanitizer run).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "geometry/circle_pose.hpp"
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

// Through the detector on rendered images: how good the best solution's normal is, by tilt.
TEST_F(CirclePoseTest, RenderedOutlinesThroughTheDetector) {
  auto det = detect::Detector::create(detect::DetectorConfig{}, target_, cam_.width, cam_.height);
  ASSERT_TRUE(det) << det.error().message;
  std::printf(
      "rendered, large pattern, 1-4 m, 6 rolls: normal error of the better solution "
      "(median / worst deg), centre error (median %% of range)\n");
  for (const double tilt : {0.0, 20.0, 40.0, 60.0}) {
    std::vector<double> angles;
    std::vector<double> rel;
    for (const double range : {1.0, 2.0, 3.0, 4.0}) {
      for (double roll = 0.0; roll < 360.0; roll += 60.0) {
        const Eigen::Isometry3d pose = render::poseFacingCamera(range, roll * kDeg, tilt * kDeg);
        const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
        LandmarkList lm;
        ASSERT_TRUE(det->detect(img.view(), {}, lm));
        const auto truth = ssl::testing::projectPatterns(target_, cam_, pose);
        const Landmark* large = ssl::testing::match(lm, truth[0], 3.0);
        if (large == nullptr || !(large->minor_px > 0.0F)) continue;
        CirclePoses c;
        if (!circlePoses(*camera_, *large, target_.patterns[0].radius_m, c)) continue;
        const Eigen::Vector3d centre = trueCentre(pose, 0);
        const auto [angle, d] = bestError(c, centre, trueNormal(pose));
        angles.push_back(angle / kDeg);
        rel.push_back(d / centre.norm());
      }
    }
    ASSERT_GE(angles.size(), 12U) << "tilt " << tilt << ": the large pattern is found";
    std::sort(angles.begin(), angles.end());
    std::sort(rel.begin(), rel.end());
    const double median = angles[angles.size() / 2];
    std::printf("  tilt %2.0f: %zu found, normal %.1f / %.1f deg, centre %.2f%%\n", tilt,
                angles.size(), median, angles.back(), 100.0 * rel[rel.size() / 2]);
    EXPECT_LT(rel[rel.size() / 2], 0.05) << "tilt " << tilt;
    if (tilt >= 40.0) {
      EXPECT_LT(median, 8.0) << "tilt " << tilt;
    }
  }
}

// The detector's outline shape (axes over major) against the exact one, the measure the
// tracker's outline_sigma is the sigma of: |S - S_true|_F / sqrt(2). Clean, blurred, murky.
TEST_F(CirclePoseTest, DetectorOutlineShapeError) {
  auto det = detect::Detector::create(detect::DetectorConfig{}, target_, cam_.width, cam_.height);
  ASSERT_TRUE(det) << det.error().message;
  struct Condition {
    const char* name;
    render::RenderOptions options;
  };
  render::RenderOptions blur;
  blur.blur_sigma_px = 1.5F;
  render::RenderOptions murky;
  murky.attenuation_per_m = 0.3F;
  murky.backscatter_dn = 80.0F;
  murky.noise_sigma_dn = 6.0F;
  murky.blur_sigma_px = 0.8F;
  const std::array<Condition, 3> conditions{
      {{"clean", render::RenderOptions{}}, {"blur 1.5 px", blur}, {"murky", murky}}};
  const auto shapeOf = [](double major, double minor, double angle) {
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    const double r = minor / major;
    Eigen::Matrix2d S;
    S << c * c + r * s * s, (1.0 - r) * c * s, (1.0 - r) * c * s, s * s + r * c * c;
    return S;
  };
  std::printf(
      "detector outline shape error |dS|/sqrt2 (RMS, p90) over 1-4 m, tilt 0-60, all "
      "three patterns:\n");
  for (const Condition& cond : conditions) {
    std::vector<double> err;
    for (const double range : {1.0, 2.0, 3.0, 4.0}) {
      for (const double tilt : {0.0, 20.0, 40.0, 60.0}) {
        for (const double roll : {0.0, 135.0}) {
          const Eigen::Isometry3d pose = render::poseFacingCamera(range, roll * kDeg, tilt * kDeg);
          const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose, cond.options);
          LandmarkList lm;
          ASSERT_TRUE(det->detect(img.view(), {}, lm));
          const auto truth = ssl::testing::projectPatterns(target_, cam_, pose);
          for (const ssl::testing::Truth& t : truth) {
            const Landmark* l = ssl::testing::match(lm, t, 3.0);
            if (l == nullptr || !(l->minor_px > 0.0F)) continue;
            const Eigen::Matrix2d d = shapeOf(l->radius_px, l->minor_px, l->axis_angle_rad) -
                                      shapeOf(t.major_px, t.minor_px, t.axis_angle_rad);
            err.push_back(d.norm() / std::sqrt(2.0));
          }
        }
      }
    }
    ASSERT_GE(err.size(), 30U) << cond.name;
    double ss = 0.0;
    for (const double e : err) ss += e * e;
    std::sort(err.begin(), err.end());
    const double rms = std::sqrt(ss / static_cast<double>(err.size()));
    std::printf("  %-12s %zu outlines: RMS %.3f, p90 %.3f, worst %.3f\n", cond.name, err.size(),
                rms, err[err.size() * 9 / 10], err.back());
    EXPECT_LT(rms, 0.15) << cond.name;
  }
}

}  // namespace
}  // namespace ssl::geometry
