// camera_info -> CameraModel: each supported distortion model, and each refusal naming its field.
#include "config/camera_model_from_info.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ssl::config {
namespace {

CameraInfo pinhole(const std::string& model, std::vector<double> coeffs) {
  CameraInfo c;
  c.image_width = 640;
  c.image_height = 480;
  c.camera_matrix = {600, 0, 320, 0, 610, 240, 0, 0, 1};
  c.distortion_model = model;
  c.distortion_coefficients = std::move(coeffs);
  c.rectification_matrix = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  return c;
}

TEST(CameraModelFromInfo, ShippedRosExampleProjectsWithItsDistortion) {
  const std::string path = SSL_SOURCE_DIR "/data/cameras/example-ros-plumb-bob.yaml";
  const auto info = loadCameraInfoYaml(path);
  ASSERT_TRUE(info) << info.error().message;
  const auto m = cameraModelFromInfo(*info, path);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->model(), geometry::DistortionModel::kPlumbBob);
  // Barrel distortion (k1 < 0) pulls an off-axis point towards the centre, compared with
  // the ideal pinhole of the same K.
  const Eigen::Vector3d p(0.4, 0.3, 1.0);
  const auto px = m->project(p);
  ASSERT_TRUE(px);
  const double ideal_u = 612.43188 * 0.4 + 321.80374;
  EXPECT_LT(px->x(), ideal_u - 5.0);
  // And unprojects back to the same direction.
  const auto b = m->unproject(*px);
  ASSERT_TRUE(b);
  EXPECT_LT((*b - p.normalized()).norm(), 1e-9);
}

TEST(CameraModelFromInfo, EachSupportedModel) {
  struct Case {
    std::string name;
    std::vector<double> coeffs;
    geometry::DistortionModel expected;
  };
  for (const Case& c :
       {Case{"plumb_bob", {-0.2, 0.05, 0.001, 0.0, 0.01}, geometry::DistortionModel::kPlumbBob},
        Case{"plumb_bob", {-0.2, 0.05, 0.001, 0.0}, geometry::DistortionModel::kPlumbBob},
        Case{"rational_polynomial",
             {-0.2, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
             geometry::DistortionModel::kPlumbBob},
        Case{"equidistant", {0.05, -0.01, 0.002, 0.0}, geometry::DistortionModel::kEquidistant},
        Case{"none", {}, geometry::DistortionModel::kNone}}) {
    const auto m = cameraModelFromInfo(pinhole(c.name, c.coeffs), "cam.yaml");
    ASSERT_TRUE(m) << c.name << ": " << m.error().message;
    EXPECT_EQ(m->model(), c.expected) << c.name;
    EXPECT_DOUBLE_EQ(m->intrinsics().fy, 610.0);
  }
}

TEST(CameraModelFromInfo, RefusalsNameTheField) {
  struct Case {
    CameraInfo info;
    std::string message;
  };
  CameraInfo stereo = pinhole("plumb_bob", {0, 0, 0, 0, 0});
  stereo.rectification_matrix[1] = 0.01;
  const Case cases[] = {
      {pinhole("plumb_bob", {0.1, 0.2, 0.3}),
       "cam.yaml: distortion_coefficients: plumb_bob needs 5 values (k1 k2 p1 p2 k3) or 4 (k3 = "
       "0), got 3"},
      {pinhole("rational_polynomial", {0, 0, 0, 0, 0, 0.1, 0, 0}),
       "cam.yaml: distortion_model: rational_polynomial with non-zero k4..k6 is not supported "
       "(supported: plumb_bob, equidistant, rational_polynomial with k4 = k5 = k6 = 0)"},
      {pinhole("equidistant", {0, 0, 0, 0, 0}),
       "cam.yaml: distortion_coefficients: equidistant needs 4 values (k1 k2 k3 k4), got 5"},
      {pinhole("", {0.1}),
       "cam.yaml: distortion_coefficients: non-zero coefficients with no distortion model"},
      {pinhole("kannala_brandt", {0, 0, 0, 0}),
       "cam.yaml: distortion_model: 'kannala_brandt' is not supported (supported: plumb_bob, "
       "equidistant, rational_polynomial with k4 = k5 = k6 = 0, none)"},
      {stereo,
       "cam.yaml: rectification_matrix: must be the identity (a monocular calibration); "
       "stereo-rectified calibrations are not supported"},
  };
  for (const Case& c : cases) {
    const auto m = cameraModelFromInfo(c.info, "cam.yaml");
    ASSERT_FALSE(m) << c.message;
    EXPECT_EQ(m.error().message, c.message);
  }
}

}  // namespace
}  // namespace ssl::config
