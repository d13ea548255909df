// Tests of the simulated camera: its mounting, what it sees of the target, and its frames.
#include "sim/sim_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "detect/detector.hpp"
#include "geometry/camera_model.hpp"
#include "sim/sim_world.hpp"
#include "test_vehicles.hpp"

namespace ssl::sim {
namespace {

using testing::testConfig;

struct Recorder : SampleSink {
  std::vector<FrameEvent> frames;
  void onFrame(const FrameEvent& f) override { frames.push_back(f); }
};

Eigen::Vector2d project(const render::PinholeIntrinsics& k, const Eigen::Vector3d& p) {
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

double imageStddev(const Image<std::uint8_t>& img) {
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      sum += img.at(x, y);
      sum_sq += img.at(x, y) * img.at(x, y);
    }
  }
  const double n = static_cast<double>(img.width()) * img.height();
  return std::sqrt(sum_sq / n - (sum / n) * (sum / n));
}

TEST(SimCamera, ForwardMountMapsCameraAxesToBodyAxes) {
  CameraParams p;
  p.position_m = Eigen::Vector3d(0.6, 0.0, -0.05);
  const SimCamera cam(p, WaterOptics{}, TargetGeometry::defaultA3(), 1);
  const Eigen::Matrix3d R = cam.T_body_cam().linear();
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitY()));  // image right = body right
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d::UnitZ()));  // image down = body down
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d::UnitX()));  // optical axis = forward
  EXPECT_TRUE(cam.T_body_cam().translation().isApprox(p.position_m));
  // Tilted 20 degrees down (negative pitch): the optical axis has a +z (down) component.
  p.pitch_rad = -0.35;
  const SimCamera down(p, WaterOptics{}, TargetGeometry::defaultA3(), 1);
  EXPECT_NEAR(down.T_body_cam().linear().col(2).z(), std::sin(0.35), 1e-12);
}

TEST(SimCamera, SeesTheTargetAheadWhereTheDetectorFindsIt) {
  SimConfig c = testConfig(2.6);  // nose (and camera) 2 m from the target
  Result<SimWorld> world = SimWorld::create(c, 5);
  ASSERT_TRUE(world.ok()) << world.error().message;
  Recorder rec;
  world->step(60'000'000, &rec);  // 60 ms: the first frame (at 50 ms)
  ASSERT_EQ(rec.frames.size(), 1U);
  const FrameEvent& f = rec.frames[0];
  EXPECT_EQ(f.t_sample_ns, 50'000'000);
  ASSERT_TRUE(f.target_present);
  // 2 m straight ahead, axes aligned (the target faces the camera).
  EXPECT_NEAR((f.T_cam_target.translation() - Eigen::Vector3d(0, 0, 2.0)).norm(), 0.0, 1e-6);
  EXPECT_TRUE(f.T_cam_target.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-6));

  const Image<std::uint8_t> img = world->renderFrame(f);
  ASSERT_EQ(img.width(), 640);
  ASSERT_EQ(img.height(), 480);
  Result<detect::Detector> det =
      detect::Detector::create(detect::DetectorConfig{}, c.world.target, 640, 480);
  ASSERT_TRUE(det.ok());
  LandmarkList found;
  ASSERT_TRUE(det->detect(img.view(), {}, found).ok());
  ASSERT_EQ(found.count, 3);
  const render::PinholeIntrinsics& k = c.vehicle.camera.intrinsics;
  for (const Pattern& pat : c.world.target.patterns) {
    const Eigen::Vector2d uv =
        project(k, f.T_cam_target * Eigen::Vector3d(pat.centre_m.x(), pat.centre_m.y(), 0.0));
    double best = 1e9;
    for (const Landmark& l : found)
      best = std::min(best, std::hypot(double{l.x} - uv.x(), double{l.y} - uv.y()));
    EXPECT_LT(best, 1.5) << "pattern at " << uv.transpose();
  }
}

// A lens with distortion (issue 16's model mismatch): the patterns are detected where the
// distorted camera model projects them, not where the ideal pinhole does (12-15 px away
// here: the target towards the image corner, 15% barrel distortion).
TEST(SimCamera, ADistortedLensMovesThePatternsWhereTheModelSays) {
  CameraParams p;
  p.supersample = 2;
  p.distortion = {-0.15, 0.0, 0.0, 0.0, 0.0};
  const TargetGeometry target = TargetGeometry::defaultA3();
  const SimCamera cam(p, WaterOptics{}, target, 1);
  FrameEvent f;
  f.target_present = true;
  f.T_cam_target = render::poseFacingCamera(2.0, 0.0, 0.0, 0.9, 0.6);
  const Image<std::uint8_t> img = cam.render(f);
  ASSERT_EQ(img.width(), 640);
  ASSERT_EQ(img.height(), 480);
  Result<detect::Detector> det =
      detect::Detector::create(detect::DetectorConfig{}, target, 640, 480);
  ASSERT_TRUE(det.ok());
  LandmarkList found;
  ASSERT_TRUE(det->detect(img.view(), {}, found).ok());
  ASSERT_EQ(found.count, 3);
  const render::PinholeIntrinsics& k = p.intrinsics;
  Result<geometry::CameraModel> lens =
      geometry::CameraModel::create({k.width, k.height, k.fx, k.fy, k.cx, k.cy},
                                    geometry::DistortionModel::kPlumbBob, p.distortion);
  ASSERT_TRUE(lens.ok());
  for (const Pattern& pat : target.patterns) {
    const Eigen::Vector3d p_cam =
        f.T_cam_target * Eigen::Vector3d(pat.centre_m.x(), pat.centre_m.y(), 0.0);
    const std::optional<Eigen::Vector2d> distorted = lens->project(p_cam);
    ASSERT_TRUE(distorted.has_value());
    const Eigen::Vector2d ideal = project(k, p_cam);
    ASSERT_GT((*distorted - ideal).norm(), 8.0);  // the test means something
    double best = 1e9;
    for (const Landmark& l : found) {
      best = std::min(best, std::hypot(double{l.x} - distorted->x(), double{l.y} - distorted->y()));
    }
    EXPECT_LT(best, 1.5) << "pattern at " << distorted->transpose() << ", ideal "
                         << ideal.transpose();
  }
}

// Without distortion the camera renders as before: the lens path is not taken.
TEST(SimCamera, NoDistortionRendersTheIdealPinhole) {
  CameraParams p;
  p.supersample = 1;
  const TargetGeometry target = TargetGeometry::defaultA3();
  FrameEvent f;
  f.target_present = true;
  f.T_cam_target = render::poseFacingCamera(2.0, 0.0, 0.0, 0.3, 0.1);
  const Image<std::uint8_t> a = SimCamera(p, WaterOptics{}, target, 1).render(f);
  render::RenderOptions o;
  o.supersample = 1;
  o.background_dn = static_cast<float>(p.background_dn);
  o.spot_x = static_cast<float>(p.intrinsics.cx);
  o.spot_y = static_cast<float>(p.intrinsics.cy);
  const Image<std::uint8_t> b = render::renderTarget(target, p.intrinsics, f.T_cam_target, o);
  ASSERT_EQ(a.width(), b.width());
  int differ = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) differ += a.at(x, y) != b.at(x, y) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
}

// A lens coefficient that is not a number is refused, by name.
TEST(SimCamera, ABrokenLensIsRefusedByName) {
  CameraParams p;
  p.distortion = {std::nan(""), 0.0, 0.0, 0.0, 0.0};
  const std::optional<std::string> e = validateCamera(p);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->find("distortion"), std::string::npos) << *e;
}

TEST(SimCamera, TargetAsideAppearsOffCentre) {
  // The vehicle turned 10 degrees to port: the target (dead ahead before) moves right.
  SimConfig c = testConfig(3.0);
  c.world.start.heading_rad = -0.1745;
  Result<SimWorld> world = SimWorld::create(c, 5);
  ASSERT_TRUE(world.ok());
  Recorder rec;
  world->step(50'000'000, &rec);
  ASSERT_EQ(rec.frames.size(), 1U);
  const Eigen::Vector3d p = rec.frames[0].T_cam_target.translation();
  EXPECT_GT(p.x(), 0.3);
  EXPECT_NEAR(p.y(), 0.0, 1e-6);
}

TEST(SimCamera, RemovedTargetLeavesOnlyBackgroundAndNoise) {
  SimConfig c = testConfig(2.6);
  TargetEvent remove;
  remove.t_s = 0.0;
  remove.kind = TargetEventKind::kRemove;
  c.world.placement.schedule = {remove};
  Result<SimWorld> world = SimWorld::create(c, 5);
  ASSERT_TRUE(world.ok());
  Recorder rec;
  world->step(50'000'000, &rec);
  ASSERT_EQ(rec.frames.size(), 1U);
  EXPECT_FALSE(rec.frames[0].target_present);
  const Image<std::uint8_t> img = world->renderFrame(rec.frames[0]);
  // Uniform background (90 DN) plus the 2 DN noise.
  EXPECT_NEAR(imageStddev(img), 2.0, 0.2);
  EXPECT_NEAR(img.at(320, 240), 90, 10);
}

// Scenario E's false targets are in the frame, at their world poses: a single self-similar
// circle is a landmark to the detector (one, where it is); the ring texture is none.
TEST(SimCamera, DistractorsAreRenderedWhereTheyStand) {
  SimConfig c = testConfig(2.6);
  TargetEvent remove;
  remove.t_s = 0.0;
  remove.kind = TargetEventKind::kRemove;
  c.world.placement.schedule = {remove};
  Distractor circle;
  circle.kind = DistractorKind::kSingleCircle;
  circle.pose.position_world_m = Eigen::Vector3d(2.6, -0.3, 1.0);  // 2 m ahead, 0.3 m left
  circle.radius_m = 0.1;
  Distractor rings = circle;
  rings.kind = DistractorKind::kRingTexture;
  rings.pose.position_world_m = Eigen::Vector3d(2.6, 0.3, 1.0);  // 0.3 m right
  c.world.distractors = {circle, rings};
  Result<SimWorld> world = SimWorld::create(c, 5);
  ASSERT_TRUE(world.ok()) << world.error().message;
  Recorder rec;
  world->step(50'000'000, &rec);
  ASSERT_EQ(rec.frames.size(), 1U);
  const Image<std::uint8_t> img = world->renderFrame(rec.frames[0]);
  const render::PinholeIntrinsics& k = c.vehicle.camera.intrinsics;
  const Eigen::Isometry3d T_cam_world = rec.frames[0].T_world_cam.inverse();
  const Eigen::Vector2d uv_circle = project(k, T_cam_world * circle.pose.position_world_m);
  const Eigen::Vector2d uv_rings = project(k, T_cam_world * rings.pose.position_world_m);
  EXPECT_NEAR(uv_circle.x(), 319.5 - 75.0, 0.5);  // 500 px x 0.3 m / 2 m
  // Ink on the circle's outermost band (0.85 R: 21 px out) and at the rings' centre; paper
  // between the disc and the sheet's edge (1.15 R).
  const int row = static_cast<int>(std::lround(uv_circle.y()));
  EXPECT_LT(img.at(static_cast<int>(std::lround(uv_circle.x() + 21.0)), row), 60);
  EXPECT_GT(img.at(static_cast<int>(std::lround(uv_circle.x() + 29.0)), row), 150);
  EXPECT_LT(img.at(static_cast<int>(std::lround(uv_rings.x())),
                   static_cast<int>(std::lround(uv_rings.y()))),
            60);
  Result<detect::Detector> det =
      detect::Detector::create(detect::DetectorConfig{}, c.world.target, 640, 480);
  ASSERT_TRUE(det.ok());
  LandmarkList found;
  ASSERT_TRUE(det->detect(img.view(), {}, found).ok());
  ASSERT_EQ(found.count, 1);
  EXPECT_LT(std::hypot(double{found[0].x} - uv_circle.x(), double{found[0].y} - uv_circle.y()),
            1.5);
}

TEST(SimCamera, FramesAreReproducibleAndNoiseDiffersBetweenFrames) {
  Result<SimWorld> world = SimWorld::create(testConfig(2.6), 5);
  ASSERT_TRUE(world.ok());
  Recorder rec;
  world->step(100'000'000, &rec);
  ASSERT_EQ(rec.frames.size(), 2U);
  const Image<std::uint8_t> a = world->renderFrame(rec.frames[0]);
  const Image<std::uint8_t> again = world->renderFrame(rec.frames[0]);
  const Image<std::uint8_t> b = world->renderFrame(rec.frames[1]);
  int same = 0;
  int differ = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      same += a.at(x, y) == again.at(x, y);
      differ += a.at(x, y) != b.at(x, y);
    }
  }
  EXPECT_EQ(same, a.width() * a.height());
  EXPECT_GT(differ, a.width() * a.height() / 2);  // the noise is drawn per frame
}

TEST(SimCamera, TurbidWaterLowersTheTargetsContrast) {
  SimConfig clear = testConfig(5.6);  // 5 m from the camera
  clear.vehicle.camera.noise_sigma_dn = 0.0;
  SimConfig turbid = clear;
  turbid.world.optics.attenuation_per_m = 0.3;
  turbid.world.optics.backscatter_dn = 70.0;
  const auto contrast = [](const SimConfig& c) {
    Result<SimWorld> w = SimWorld::create(c, 1);
    Recorder rec;
    w->step(50'000'000, &rec);
    return imageStddev(w->renderFrame(rec.frames.at(0)));
  };
  const double c_clear = contrast(clear);
  const double c_turbid = contrast(turbid);
  // exp(-0.3 * 5) = 0.22 of the contrast survives.
  EXPECT_NEAR(c_turbid / c_clear, std::exp(-1.5), 0.05);
}

}  // namespace
}  // namespace ssl::sim
