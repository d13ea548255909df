// The telemetry row of a controller record (with the simulator's truth when there is one).
#include "telemetry_row.hpp"

#include <algorithm>

namespace ssl::auv_homing {

TelemetryRecord telemetryOf(const ControlRecord& r, std::int64_t t0_ns,
                            const std::optional<Eigen::Vector3d>& true_target_body_m) {
  TelemetryRecord t;
  t.t_s = 1e-9 * static_cast<double>(r.t_ns - t0_ns);
  t.state = r.out.state;
  t.landmarks = static_cast<std::uint8_t>(std::clamp(r.landmarks, 0, 255));
  t.failsafe_reasons = r.out.failsafe.active;
  t.yaw_rad = r.sensors.attitude.yaw_rad;
  t.yaw_demand_rad = r.out.yaw_demand_rad;
  t.depth_m = r.sensors.depth_m;
  t.depth_demand_m = r.out.depth_demand_m;
  if (r.track_status == tracking::TrackStatus::kTracking) {
    t.range_m = r.range_m;
    t.target_x_m = r.target_vehicle_m.x();
    t.target_y_m = r.target_vehicle_m.y();
    t.target_z_m = r.target_vehicle_m.z();
  }
  t.confidence = r.confidence;
  t.collision_adc = r.sensors.collision_adc;
  for (std::size_t i = 0; i < t.thruster_cmd.size(); ++i) {
    t.thruster_cmd[i] = i < static_cast<std::size_t>(r.out.thruster_count)
                            ? static_cast<float>(r.out.thrusters[static_cast<Eigen::Index>(i)])
                            : 0.0F;
  }
  t.latency_ms = r.latency_ms > 0.0 ? r.latency_ms : kNoValue;
  t.deadline_misses = r.deadline_misses;
  t.full_frame = r.full_frame;
  if (true_target_body_m) {
    t.true_target_x_m = true_target_body_m->x();
    t.true_target_y_m = true_target_body_m->y();
    t.true_target_z_m = true_target_body_m->z();
    t.true_range_m = true_target_body_m->norm();
  }
  return t;
}

}  // namespace ssl::auv_homing
