// VehicleErrors: how a world's vehicle differs from its vehicle file (model-mismatch tests).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ssl::sim {

struct VehicleConfig;

// A world can say that the vehicle in it is not quite the one its file describes: the service
// under test is configured with the file's nominal values (its calibration and allocation),
// the simulator runs the vehicle these errors make of them. The defaults change nothing.
struct VehicleErrors {
  // The camera: fx and fy times focal_scale, (cx, cy) + principal_point_px, the lens's
  // plumb_bob distortion (replacing the file's), the mounting angles + mount_rad (heading,
  // pitch, roll; CameraParams' convention).
  double focal_scale = 1.0;
  Eigen::Vector2d principal_point_px = Eigen::Vector2d::Zero();
  std::optional<std::array<double, 5>> distortion;
  Eigen::Vector3d mount_rad = Eigen::Vector3d::Zero();
  // Per thruster, in command order: the delivered thrust's factor (max_forward_n and
  // max_reverse_n times it; 0.5: a fouled propeller). Empty: all 1.
  std::vector<double> thrust_gain;
  // Added to the gyro's turn-on bias (body axes, rad/s).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();

  [[nodiscard]] bool any() const;
};

// A message naming the offending field ("thrust_gain[2]: must be in (0, 2]") or nothing;
// `thrusters` is the vehicle's count (thrust_gain must have as many entries, or none).
std::optional<std::string> validateVehicleErrors(const VehicleErrors& errors,
                                                 std::size_t thrusters);

// `nominal` with `errors` applied (the vehicle the simulator runs).
VehicleConfig withVehicleErrors(const VehicleConfig& nominal, const VehicleErrors& errors);

}  // namespace ssl::sim
