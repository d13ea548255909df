// The camera model (core/geometry) of a ROS camera_info calibration.
#pragma once

#include <string>

#include "base/result.hpp"
#include "config/camera_info_yaml.hpp"
#include "geometry/camera_model.hpp"

namespace ssl::config {

// Maps camera_info's distortion_model onto geometry::DistortionModel:
//   "plumb_bob" (k1 k2 p1 p2 k3; 4 values are taken as k3 = 0), "equidistant" (k1..k4, the
//   fish-eye model of OpenCV and ROS), "rational_polynomial" (k1 k2 p1 p2 k3 k4 k5 k6) only
//   when k4 = k5 = k6 = 0, where it is plumb_bob, and "" / "none" with every coefficient 0.
// Anything else is refused with the field and what is supported, naming `source` (the file):
// a model we would silently approximate would put every bearing off by the difference.
// Only the monocular part is used (camera_matrix, distortion); a rectification matrix other
// than the identity is refused (a stereo-rectified calibration would need the rectified
// image, which the detector does not see).
Result<geometry::CameraModel> cameraModelFromInfo(const CameraInfo& info,
                                                  const std::string& source);

}  // namespace ssl::config
