// Loading a camera calibration from a ROS camera_info YAML file (camera_calibration's format).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "base/result.hpp"

namespace ssl::config {

// The calibration as ROS stores it (sensor_msgs/CameraInfo). Matrices are row-major.
struct CameraInfo {
  std::string camera_name;  // empty when absent
  int image_width = 0;      // pixels
  int image_height = 0;
  // K = [fx 0 cx; 0 fy cy; 0 0 1], pixels; (0, 0) is the centre of the top-left pixel.
  std::array<double, 9> camera_matrix{};
  // "plumb_bob" (k1 k2 t1 t2 k3), "rational_polynomial" (8), "equidistant" (4), ...: the
  // coefficients are kept as given; the camera models that use them come later.
  std::string distortion_model;
  std::vector<double> distortion_coefficients;
  // Stereo rectification R (identity for a monocular camera) and projection P = K' [R | t].
  std::array<double, 9> rectification_matrix{};
  std::array<double, 12> projection_matrix{};

  [[nodiscard]] double fx() const { return camera_matrix[0]; }
  [[nodiscard]] double fy() const { return camera_matrix[4]; }
  [[nodiscard]] double cx() const { return camera_matrix[2]; }
  [[nodiscard]] double cy() const { return camera_matrix[5]; }
};

// Parses a camera_info file. The format (data/cameras/*.yaml):
//   image_width: 640
//   image_height: 480
//   camera_name: forward
//   camera_matrix: {rows: 3, cols: 3, data: [500, 0, 319.5, 0, 500, 239.5, 0, 0, 1]}
//   distortion_model: plumb_bob
//   distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
//   rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
//   projection_matrix: {rows: 3, cols: 4, data: [500, 0, 319.5, 0, 0, 500, 239.5, 0, 0, 0, 1, 0]}
// Every field but camera_name is required and unknown keys are refused (a typo must not
// silently drop a field). Each matrix must have rows * cols == size of data and the shape
// above (distortion: 1 row). Image size and fx, fy must be positive. Errors name the file,
// the line and the field: "cam.yaml:3: camera_matrix: rows * cols = 9 but data has 8 values".
Result<CameraInfo> loadCameraInfoYaml(const std::string& path);
Result<CameraInfo> parseCameraInfoYaml(const std::string& text, const std::string& name);

}  // namespace ssl::config
