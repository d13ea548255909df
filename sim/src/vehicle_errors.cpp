// VehicleErrors: the checks and the perturbed vehicle.
#include "sim/vehicle_errors.hpp"

#include <cmath>

#include "sim/sim_world.hpp"

namespace ssl::sim {

bool VehicleErrors::any() const {
  bool gains = false;
  for (double g : thrust_gain) gains = gains || g != 1.0;
  return focal_scale != 1.0 || !principal_point_px.isZero() || distortion.has_value() ||
         !mount_rad.isZero() || gains || !gyro_bias_rad_s.isZero();
}

std::optional<std::string> validateVehicleErrors(const VehicleErrors& e, std::size_t thrusters) {
  if (!(e.focal_scale >= 0.5 && e.focal_scale <= 2.0)) return "focal_scale: must be in [0.5, 2]";
  if (!e.principal_point_px.allFinite()) return "principal_point_px: must be finite";
  if (e.distortion) {
    for (double k : *e.distortion) {
      if (!std::isfinite(k)) return "distortion: must be finite";
    }
  }
  if (!e.mount_rad.allFinite()) return "mount_deg: must be finite";
  if (!e.gyro_bias_rad_s.allFinite()) return "gyro_bias_deg_s: must be finite";
  if (!e.thrust_gain.empty() && e.thrust_gain.size() != thrusters) {
    return "thrust_gain: " + std::to_string(e.thrust_gain.size()) + " entries, the vehicle has " +
           std::to_string(thrusters) + " thrusters";
  }
  for (std::size_t i = 0; i < e.thrust_gain.size(); ++i) {
    if (!(e.thrust_gain[i] > 0.0 && e.thrust_gain[i] <= 2.0)) {
      return "thrust_gain[" + std::to_string(i) + "]: must be in (0, 2]";
    }
  }
  return std::nullopt;
}

VehicleConfig withVehicleErrors(const VehicleConfig& nominal, const VehicleErrors& e) {
  VehicleConfig v = nominal;
  CameraParams& c = v.camera;
  c.intrinsics.fx *= e.focal_scale;
  c.intrinsics.fy *= e.focal_scale;
  c.intrinsics.cx += e.principal_point_px.x();
  c.intrinsics.cy += e.principal_point_px.y();
  if (e.distortion) c.distortion = *e.distortion;
  c.heading_rad += e.mount_rad.x();
  c.pitch_rad += e.mount_rad.y();
  c.roll_rad += e.mount_rad.z();
  for (std::size_t i = 0; i < e.thrust_gain.size() && i < v.vehicle.thrusters.size(); ++i) {
    v.vehicle.thrusters[i].max_forward_n *= e.thrust_gain[i];
    v.vehicle.thrusters[i].max_reverse_n *= e.thrust_gain[i];
  }
  v.imu.gyro_bias_rad_s += e.gyro_bias_rad_s;
  return v;
}

}  // namespace ssl::sim
