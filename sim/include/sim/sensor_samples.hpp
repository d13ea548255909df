// The samples the simulated sensors deliver, each stamped with its sample time (ns).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace ssl::sim {

// What an AHRS-style IMU reports (e.g. a DroneCAN ahrs.Solution / ahrs.RawIMU node).
struct ImuSample {
  std::int64_t t_sample_ns = 0;  // simulation time of the sample
  // Estimated attitude, body -> NED (roll and pitch from gravity, heading with a bias).
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();  // angular rate, body frame
  // Specific force, body frame: (0, 0, -g) for a vehicle at rest and level.
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

// What a pressure sensor reports (e.g. DroneCAN air_data.StaticPressure, underwater).
struct DepthSample {
  std::int64_t t_sample_ns = 0;
  double pressure_pa = 0.0;  // absolute
  // Depth of the sensor computed from the pressure with the configured water density and
  // surface pressure (what the vehicle's software would compute); 0 at the surface.
  double depth_m = 0.0;
};

// The frontal collision sensor's ADC reading (0..full scale; rises on contact).
struct CollisionSample {
  std::int64_t t_sample_ns = 0;
  std::uint16_t adc = 0;
};

}  // namespace ssl::sim
