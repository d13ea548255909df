// TargetProjector and validateConfig: the frames, detectability, and the errors of create().
#include "tracking/target_projector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/outline_ellipse.hpp"
#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::forwardCamera;
using testing::kDeg;
using testing::testCamera;

// A target 4 m straight ahead of the vehicle, facing it (target z along vehicle x).
Eigen::Quaterniond facingVehicle() {
  Eigen::Matrix3d R;                    // columns: target x, y, z in vehicle coordinates
  R.col(0) = Eigen::Vector3d(0, 1, 0);  // right on the sheet = vehicle right
  R.col(1) = Eigen::Vector3d(0, 0, 1);  // down on the sheet = vehicle down
  R.col(2) = Eigen::Vector3d(1, 0, 0);  // into the sheet = forward
  return Eigen::Quaterniond(R);
}

TargetProjector makeProjector(const TrackerConfig& config = TrackerConfig{}) {
  return TargetProjector::create(testCamera(), TargetGeometry::defaultA3(), forwardCamera(), config)
      .value();
}

TEST(TargetProjector, ProjectsThroughTheExtrinsics) {
  const TargetProjector p = makeProjector();
  ProjectedTarget out;
  const Eigen::Vector3d t_v(4.4, 0.3, -0.1);  // 4 m ahead of the camera, 0.3 m right
  p.project(facingVehicle(), t_v, out);
  const TargetGeometry target = TargetGeometry::defaultA3();
  for (std::size_t i = 0; i < 3; ++i) {
    // By hand: camera at (0.4, 0, -0.1) in the vehicle, x_cam = y_v, y_cam = z_v, z_cam = x_v.
    const Eigen::Vector3d c_v =
        t_v + facingVehicle() * Eigen::Vector3d(target.patterns[i].centre_m.x(),
                                                target.patterns[i].centre_m.y(), 0);
    const Eigen::Vector3d c_cam(c_v.y(), c_v.z() + 0.1, c_v.x() - 0.4);
    ASSERT_TRUE(out[i].projects);
    EXPECT_NEAR(out[i].centre_px.x(), 500.0 * c_cam.x() / c_cam.z() + 319.5, 1e-9);
    EXPECT_NEAR(out[i].centre_px.y(), 500.0 * c_cam.y() / c_cam.z() + 239.5, 1e-9);
    EXPECT_NEAR(out[i].radius_px, 500.0 * target.patterns[i].radius_m / c_cam.z(), 1e-9);
    EXPECT_NEAR(out[i].detect_probability, TrackerConfig{}.detection_probability, 1e-12);
    EXPECT_EQ(out[i].role, target.patterns[i].role);
  }
}

// The predicted outline's shape is geometry::predictOutline's axes over its major axis, for
// a pinhole camera (closed form) and a distorted one (differences), tilted and off-centre.
TEST(TargetProjector, OutlineShapeIsThePredictedOutlines) {
  const TargetGeometry target = TargetGeometry::defaultA3();
  const auto distorted = [] {
    const geometry::CameraIntrinsics in{640, 480, 500.0, 500.0, 319.5, 239.5};
    const std::array<double, 5> k{-0.25, 0.08, 0.001, -0.001, 0.0};
    return geometry::CameraModel::create(in, geometry::DistortionModel::kPlumbBob, k).value();
  };
  for (const bool with_distortion : {false, true}) {
    const geometry::CameraModel camera = with_distortion ? distorted() : testCamera();
    TrackerConfig on;
    on.outline_sigma = 0.08;
    const TargetProjector p = TargetProjector::create(camera, target, forwardCamera(), on).value();
    for (const double yaw_deg : {0.0, 30.0, 60.0}) {
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ())) *
          facingVehicle();
      const Eigen::Vector3d t_v(2.4, 0.5, 0.3);
      ProjectedTarget out;
      p.project(q, t_v, out);
      const Eigen::Matrix3d R_cv = p.R_cam_vehicle();
      const Eigen::Matrix3d R = R_cv * q.toRotationMatrix();
      const Eigen::Vector3d t = R_cv * t_v + p.t_cam_vehicle();
      for (std::size_t i = 0; i < 3; ++i) {
        ASSERT_TRUE(out[i].projects);
        ASSERT_TRUE(out[i].has_shape);
        const Eigen::Vector3d c(target.patterns[i].centre_m.x(), target.patterns[i].centre_m.y(),
                                0.0);
        const auto e = geometry::predictOutline(camera, R, t, c, target.patterns[i].radius_m);
        ASSERT_TRUE(e);
        // 1e-3: both sides take forward differences under distortion, with other steps (and
        // sigma_s is 0.08).
        EXPECT_LT((out[i].shape - e->axes / e->major_px).norm(), 1e-3)
            << "distortion " << with_distortion << " yaw " << yaw_deg << " pattern " << i;
      }
    }
  }
  // Off: no shape.
  TrackerConfig off;
  off.outline_sigma = 0.0;
  ProjectedTarget out;
  makeProjector(off).project(facingVehicle(), Eigen::Vector3d(4.4, 0.0, 0.0), out);
  EXPECT_FALSE(out[0].has_shape);
}

TEST(TargetProjector, Detectability) {
  const TrackerConfig config;
  const TargetProjector p = makeProjector(config);
  ProjectedTarget out;
  // Behind the camera.
  p.project(facingVehicle(), Eigen::Vector3d(-3.0, 0, 0), out);
  for (const auto& o : out) EXPECT_EQ(o.detect_probability, 0.0);
  // Off the image (far to the right): projects, not detectable.
  p.project(facingVehicle(), Eigen::Vector3d(4.4, 4.0, 0), out);
  for (const auto& o : out) EXPECT_EQ(o.detect_probability, 0.0);
  // Seen from behind (the sheet turned round).
  const Eigen::Quaterniond back =
      facingVehicle() *
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()));
  p.project(back, Eigen::Vector3d(4.4, 0, -0.1), out);
  for (const auto& o : out) EXPECT_EQ(o.detect_probability, 0.0);
  // Far away: the small patterns (2.5 px at 10 m) are marginal, the large (5 px) ramps.
  p.project(facingVehicle(), Eigen::Vector3d(10.4, 0, -0.1), out);
  EXPECT_NEAR(out[1].detect_probability,
              config.detection_probability * config.marginal_detectability, 1e-12);
  const double ramp =
      std::clamp(2.0 * (out[0].radius_px / config.min_detectable_radius_px - 1.0), 0.0, 1.0);
  EXPECT_GT(ramp, 0.0);
  EXPECT_LT(ramp, 1.0);
  EXPECT_NEAR(out[0].detect_probability,
              config.detection_probability *
                  (config.marginal_detectability + (1.0 - config.marginal_detectability) * ramp),
              1e-12);
  // Oblique (80 degrees, beyond max_view_angle_rad): marginal.
  const Eigen::Quaterniond oblique =
      facingVehicle() * Eigen::Quaterniond(Eigen::AngleAxisd(80 * kDeg, Eigen::Vector3d::UnitY()));
  p.project(oblique, Eigen::Vector3d(2.4, 0, -0.1), out);
  EXPECT_NEAR(out[0].detect_probability,
              config.detection_probability * config.marginal_detectability, 1e-12);
}

TEST(TargetProjector, CreateRefusesBadExtrinsicsAndTargets) {
  Eigen::Isometry3d mirrored = forwardCamera();
  mirrored.linear().col(0) *= -1.0;  // a left-handed camera frame
  auto r =
      TargetProjector::create(testCamera(), TargetGeometry::defaultA3(), mirrored, TrackerConfig{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("T_vehicle_cam"), std::string::npos) << r.error().message;
  Eigen::Isometry3d nan = forwardCamera();
  nan.translation().x() = std::nan("");
  r = TargetProjector::create(testCamera(), TargetGeometry::defaultA3(), nan, TrackerConfig{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not finite"), std::string::npos) << r.error().message;
  TargetGeometry two = TargetGeometry::defaultA3();
  two.patterns.pop_back();
  r = TargetProjector::create(testCamera(), two, forwardCamera(), TrackerConfig{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("target: "), std::string::npos) << r.error().message;
}

TEST(TrackerConfig, DefaultsAreValidAndEachBadFieldIsNamed) {
  EXPECT_FALSE(validateConfig(TrackerConfig{}).has_value());
  const auto expectField = [](TrackerConfig c, const char* field) {
    const auto e = validateConfig(c);
    ASSERT_TRUE(e.has_value()) << field;
    EXPECT_EQ(e->rfind(field, 0), 0U) << *e;
  };
  TrackerConfig c;
  c.num_particles = 0;
  expectField(c, "num_particles: must be in [1, 1000000], got 0");
  c = {};
  c.pixel_sigma_px = 0.0;
  expectField(c, "pixel_sigma_px");
  c = {};
  c.detection_probability = 1.0;  // would make (1 - d) zero: log of 0
  expectField(c, "detection_probability");
  c = {};
  c.false_landmarks_per_frame = std::nan("");
  expectField(c, "false_landmarks_per_frame");
  c = {};
  c.max_landmarks = 33;
  expectField(c, "max_landmarks");
  c = {};
  c.loss_timeout_s = -1.0;
  expectField(c, "loss_timeout_s");
  c = {};
  c.reinit_fraction = 0.0;
  expectField(c, "reinit_fraction");
  c = {};
  c.candidate_injection_fraction = 0.9;
  expectField(c, "candidate_injection_fraction");
  c = {};
  c.max_view_angle_rad = 2.0;
  expectField(c, "max_view_angle_rad");
}

}  // namespace
}  // namespace ssl::tracking
