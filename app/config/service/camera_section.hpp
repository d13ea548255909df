// CameraSection: auv-homing.yaml's `camera:` (device, calibration, model, extrinsics).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "drivers/v4l2_camera.hpp"
#include "geometry/camera_model.hpp"

namespace ssl::config {

struct CameraSection {
  // The V4L2 device as drivers::V4l2Camera takes it: path or bus_info, width, height,
  // pixel formats (best first), frame rate, buffer count, exposure, gain. With hal: sim,
  // width and height are the simulated camera's.
  drivers::V4l2CameraConfig device;
  // The calibration file (absolute once loaded); empty with hal: sim when the model is the
  // simulated camera's own (no `calibration` key).
  std::string calibration_path;
  // The camera model the detector and the pose use. Always set when loadServiceConfig
  // succeeds (CameraModel has no default state, hence the optional).
  std::optional<geometry::CameraModel> model;
  // X_vehicle = T_vehicle_cam X_cam (config/extrinsics_yaml.hpp); with hal: sim and no
  // `extrinsics`, the simulated camera's mount.
  Eigen::Isometry3d T_vehicle_cam = Eigen::Isometry3d::Identity();
};

}  // namespace ssl::config
