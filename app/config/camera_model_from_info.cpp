// camera_info -> CameraModel: distortion model names and coefficient counts.
#include "config/camera_model_from_info.hpp"

#include <cmath>
#include <span>

namespace ssl::config {
namespace {

Error fieldError(const std::string& source, const std::string& field, const std::string& msg) {
  return Error{source + ": " + field + ": " + msg};
}

bool allZero(std::span<const double> v) {
  for (double x : v) {
    if (x != 0.0) return false;
  }
  return true;
}

}  // namespace

Result<geometry::CameraModel> cameraModelFromInfo(const CameraInfo& info,
                                                  const std::string& source) {
  const std::array<double, 9> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (std::size_t i = 0; i < 9; ++i) {
    if (std::abs(info.rectification_matrix[i] - identity[i]) > 1e-9) {
      return fieldError(source, "rectification_matrix",
                        "must be the identity (a monocular calibration); stereo-rectified "
                        "calibrations are not supported");
    }
  }
  const std::vector<double>& d = info.distortion_coefficients;
  const std::string& name = info.distortion_model;
  geometry::DistortionModel model = geometry::DistortionModel::kNone;
  std::vector<double> coeffs;
  if (name == "plumb_bob") {
    if (d.size() != 5 && d.size() != 4) {
      return fieldError(source, "distortion_coefficients",
                        "plumb_bob needs 5 values (k1 k2 p1 p2 k3) or 4 (k3 = 0), got " +
                            std::to_string(d.size()));
    }
    model = geometry::DistortionModel::kPlumbBob;
    coeffs = d;
    if (coeffs.size() == 4) coeffs.push_back(0.0);
  } else if (name == "rational_polynomial") {
    if (d.size() != 8) {
      return fieldError(source, "distortion_coefficients",
                        "rational_polynomial needs 8 values (k1 k2 p1 p2 k3 k4 k5 k6), got " +
                            std::to_string(d.size()));
    }
    if (!allZero(std::span<const double>(d).subspan(5))) {
      return fieldError(source, "distortion_model",
                        "rational_polynomial with non-zero k4..k6 is not supported (supported: "
                        "plumb_bob, equidistant, rational_polynomial with k4 = k5 = k6 = 0)");
    }
    model = geometry::DistortionModel::kPlumbBob;
    coeffs.assign(d.begin(), d.begin() + 5);
  } else if (name == "equidistant" || name == "fisheye") {
    if (d.size() != 4) {
      return fieldError(
          source, "distortion_coefficients",
          "equidistant needs 4 values (k1 k2 k3 k4), got " + std::to_string(d.size()));
    }
    model = geometry::DistortionModel::kEquidistant;
    coeffs = d;
  } else if (name.empty() || name == "none") {
    if (!allZero(d)) {
      return fieldError(source, "distortion_coefficients",
                        "non-zero coefficients with no distortion model");
    }
  } else {
    return fieldError(source, "distortion_model",
                      "'" + name +
                          "' is not supported (supported: plumb_bob, equidistant, "
                          "rational_polynomial with k4 = k5 = k6 = 0, none)");
  }
  const geometry::CameraIntrinsics in{info.image_width, info.image_height, info.fx(),
                                      info.fy(),        info.cx(),         info.cy()};
  Result<geometry::CameraModel> m = geometry::CameraModel::create(in, model, coeffs);
  if (!m) return m.error().withContext(source);
  return m;
}

}  // namespace ssl::config
