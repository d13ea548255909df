// Tests of the ROS camera_info YAML loader: the shipped file, and every way a file can be wrong.
#include "config/camera_info_yaml.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ssl::config {
namespace {

TEST(CameraInfoYaml, ShippedDefaultCamera) {
  const auto c = loadCameraInfoYaml(SSL_SOURCE_DIR "/data/cameras/default-640x480.yaml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->camera_name, "default-640x480");
  EXPECT_EQ(c->image_width, 640);
  EXPECT_EQ(c->image_height, 480);
  EXPECT_DOUBLE_EQ(c->fx(), 500.0);
  EXPECT_DOUBLE_EQ(c->fy(), 500.0);
  EXPECT_DOUBLE_EQ(c->cx(), 319.5);
  EXPECT_DOUBLE_EQ(c->cy(), 239.5);
  EXPECT_EQ(c->distortion_model, "plumb_bob");
  EXPECT_EQ(c->distortion_coefficients, std::vector<double>(5, 0.0));
  EXPECT_DOUBLE_EQ(c->rectification_matrix[0], 1.0);
  EXPECT_DOUBLE_EQ(c->rectification_matrix[4], 1.0);
  EXPECT_DOUBLE_EQ(c->rectification_matrix[8], 1.0);
  EXPECT_DOUBLE_EQ(c->projection_matrix[0], 500.0);
  EXPECT_DOUBLE_EQ(c->projection_matrix[2], 319.5);
  EXPECT_DOUBLE_EQ(c->projection_matrix[10], 1.0);
  EXPECT_DOUBLE_EQ(c->projection_matrix[11], 0.0);
}

TEST(CameraInfoYaml, MissingFileNamesIt) {
  const auto r = loadCameraInfoYaml("/nonexistent/cam.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/cam.yaml: cannot open");
}

// What camera_calibration writes (block style; line numbers below refer to this).
const std::string kBase =
    "image_width: 1280\n"                                      // 1
    "image_height: 720\n"                                      // 2
    "camera_name: forward\n"                                   // 3
    "camera_matrix:\n"                                         // 4
    "  rows: 3\n"                                              // 5
    "  cols: 3\n"                                              // 6
    "  data: [900.5, 0, 640.2, 0, 901.5, 360.1, 0, 0, 1]\n"    // 7
    "distortion_model: rational_polynomial\n"                  // 8
    "distortion_coefficients:\n"                               // 9
    "  rows: 1\n"                                              // 10
    "  cols: 8\n"                                              // 11
    "  data: [-0.1, 0.02, 0.001, -0.002, 0, 0.1, 0.01, 0]\n"   // 12
    "rectification_matrix:\n"                                  // 13
    "  rows: 3\n"                                              // 14
    "  cols: 3\n"                                              // 15
    "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"                    // 16
    "projection_matrix:\n"                                     // 17
    "  rows: 3\n"                                              // 18
    "  cols: 4\n"                                              // 19
    "  data: [880, 0, 641, 0, 0, 882, 359, 0, 0, 0, 1, 0]\n";  // 20

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(CameraInfoYaml, ParsesEveryField) {
  const auto c = parseCameraInfoYaml(kBase, "cam.yaml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->camera_name, "forward");
  EXPECT_EQ(c->image_width, 1280);
  EXPECT_EQ(c->image_height, 720);
  EXPECT_DOUBLE_EQ(c->fx(), 900.5);
  EXPECT_DOUBLE_EQ(c->fy(), 901.5);
  EXPECT_DOUBLE_EQ(c->cx(), 640.2);
  EXPECT_DOUBLE_EQ(c->cy(), 360.1);
  EXPECT_EQ(c->distortion_model, "rational_polynomial");
  ASSERT_EQ(c->distortion_coefficients.size(), 8U);
  EXPECT_DOUBLE_EQ(c->distortion_coefficients[0], -0.1);
  EXPECT_DOUBLE_EQ(c->projection_matrix[5], 882.0);
  // camera_name is optional.
  const auto unnamed = parseCameraInfoYaml(replaced(kBase, "camera_name: forward\n", ""), "c");
  ASSERT_TRUE(unnamed.ok()) << unnamed.error().message;
  EXPECT_EQ(unnamed->camera_name, "");
}

TEST(CameraInfoYaml, ErrorsNameFileLineAndField) {
  struct Case {
    std::string text;
    std::string expected;  // message prefix after "cam.yaml:"
  };
  const std::vector<Case> cases = {
      {"", "1: empty document"},
      {"[1, 2]", "1: expected a map"},
      {"image_width: [1\n", "2: YAML syntax error"},
      {replaced(kBase, "image_width: 1280\n", ""), "1: image_width: missing required field"},
      {replaced(kBase,
                "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [880, 0, 641, 0, 0, "
                "882, 359, 0, 0, 0, 1, 0]\n",
                ""),
       "1: projection_matrix: missing required field"},
      {replaced(kBase, "image_height: 720", "image_height: -5"),
       "2: image_height: expected a positive integer, got '-5'"},
      {replaced(kBase, "image_height: 720", "image_height: 7.5"),
       "2: image_height: expected a positive integer"},
      {replaced(kBase, "image_height: 720", "image_hieght: 720"), "2: image_hieght: unknown key"},
      {replaced(kBase, "900.5, 0, 640.2,", "900.5, 0,"),
       "7: camera_matrix: rows * cols = 9 but data has 8 values"},
      {replaced(kBase, "  cols: 8\n", "  cols: 7\n"),
       "12: distortion_coefficients: rows * cols = 7 but data has 8 values"},
      {replaced(kBase, "  rows: 3\n  cols: 4\n", "  rows: 4\n  cols: 3\n"),
       "18: projection_matrix: expected 3x4, got 4x3"},
      {replaced(kBase, "  cols: 3\n  data: [900.5", "  data: [900.5"),
       "4: camera_matrix.cols: missing required field"},
      {replaced(kBase, "0, 901.5, 360.1", "0, abc, 360.1"),
       "7: camera_matrix.data[4]: expected a finite number, got 'abc'"},
      {replaced(kBase, "[900.5,", "[-900.5,"), "4: camera_matrix: fx and fy must be > 0"},
      {replaced(kBase, "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]", "  data: 1"),
       "16: rectification_matrix.data: expected a list of numbers"},
      {replaced(kBase, "distortion_model: rational_polynomial", "distortion_model: [a]"),
       "8: distortion_model: expected a string"},
      {replaced(kBase,
                "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [900.5, 0, 640.2, 0, "
                "901.5, 360.1, 0, 0, 1]\n",
                "camera_matrix: 3\n"),
       "4: camera_matrix: expected a map"},
  };
  for (const Case& c : cases) {
    const auto r = parseCameraInfoYaml(c.text, "cam.yaml");
    ASSERT_FALSE(r.ok()) << c.expected;
    EXPECT_EQ(r.error().message.rfind("cam.yaml:" + c.expected, 0), 0U)
        << "expected 'cam.yaml:" << c.expected << "', got '" << r.error().message << "'";
  }
}

}  // namespace
}  // namespace ssl::config
