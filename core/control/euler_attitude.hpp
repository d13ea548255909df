// attitudeOf: the controller's Attitude (ZYX Euler angles, body rates) of an IMU attitude.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "control/homing_controller.hpp"

namespace ssl::control {

// q_world_body: body -> NED (unit); rate_body_rad_s: the gyro, body frame; t_ns: the sample's
// time. The body rates are given as the Euler rates: exact enough for the small roll and pitch
// of a hovering vehicle with its centre of buoyancy above its centre of gravity.
[[nodiscard]] Attitude attitudeOf(const Eigen::Quaterniond& q_world_body,
                                  const Eigen::Vector3d& rate_body_rad_s,
                                  std::int64_t t_ns) noexcept;

}  // namespace ssl::control
