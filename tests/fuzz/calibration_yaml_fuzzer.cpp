// Fuzz target: the calibration loaders (ROS camera_info, the camera model built from it, the
// camera's extrinsics).
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/camera_info_yaml.hpp"
#include "config/camera_model_from_info.hpp"
#include "config/extrinsics_yaml.hpp"
#include "fuzz_check.hpp"

namespace {

const std::string kName = "fuzz.yaml";

bool namesFile(const std::string& message) { return message.rfind(kName + ":", 0) == 0; }

// A model that was accepted is used on the pixels of its image: its image centre and corners
// unproject to unit bearings or to nullopt, never to NaN, and a bearing projects to a finite
// pixel or nullopt.
void exercise(const ssl::geometry::CameraModel& model, int width, int height) {
  const double w = width - 1;
  const double h = height - 1;
  for (const Eigen::Vector2d& px :
       {Eigen::Vector2d(w / 2, h / 2), Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0),
        Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)}) {
    const auto bearing = model.unproject(px);
    if (!bearing) continue;
    FUZZ_CHECK(bearing->allFinite());
    FUZZ_CHECK(std::abs(bearing->norm() - 1.0) < 1e-6);
    if (const auto back = model.project(*bearing)) FUZZ_CHECK(back->allFinite());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  auto info = ssl::config::parseCameraInfoYaml(text, kName);
  if (!info.ok()) {
    FUZZ_CHECK(namesFile(info.error().message));
  } else {
    FUZZ_CHECK(info->image_width > 0 && info->image_height > 0);
    auto model = ssl::config::cameraModelFromInfo(*info, kName);
    if (!model.ok()) {
      FUZZ_CHECK(namesFile(model.error().message));
    } else {
      exercise(*model, info->image_width, info->image_height);
    }
  }

  // Accepted extrinsics are a proper rigid transform: finite, R orthonormal, det R = +1.
  auto T = ssl::config::parseExtrinsicsYaml(text, kName);
  if (!T.ok()) {
    FUZZ_CHECK(namesFile(T.error().message));
  } else {
    const Eigen::Matrix3d R = T->linear();
    FUZZ_CHECK(R.allFinite() && T->translation().allFinite());
    FUZZ_CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
    FUZZ_CHECK(std::abs(R.determinant() - 1.0) < 1e-9);
  }
  return 0;
}
