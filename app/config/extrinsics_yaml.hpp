// The camera's mounting on the vehicle (extrinsics) from YAML.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "base/result.hpp"

namespace ssl::config {

// Frames. Vehicle (body): x forward, y right, z down (FRD, as Fossen, ArduSub and PX4 use).
// Camera: OpenCV, x right, y down, z along the optical axis.
// The camera looking straight ahead, upright, is the nominal mount: optical axis along the
// vehicle's x, image right along y, image down along z. Its rotation:
Eigen::Matrix3d nominalForwardCamera();

// The extrinsics as configured:
//   translation_m: [0.30, 0.0, 0.05]   # the camera's optical centre in the vehicle frame (m)
//   mount_rpy_deg: [0.0, -10.0, 0.0]   # optional; the camera's roll, pitch, yaw (degrees)
//                                       # relative to the nominal mount, in the vehicle frame
//                                       # (ZYX: yaw, then pitch, then roll); pitch > 0 tilts
//                                       # the optical axis up (nose-up convention)
// giving T_vehicle_cam (X_vehicle = T_vehicle_cam X_cam), i.e.
//   R_vehicle_cam = Rz(yaw) Ry(pitch) Rx(roll) nominalForwardCamera().
// Both lists must hold exactly three finite numbers; unknown keys are refused.
Result<Eigen::Isometry3d> parseExtrinsicsYaml(const std::string& text, const std::string& name);

// The same from a file; errors start with the path.
Result<Eigen::Isometry3d> loadExtrinsicsYaml(const std::string& path);

}  // namespace ssl::config
