// AttitudeSample: the vehicle's attitude and gyro rate at one IMU sample.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace ssl::tracking {

// One IMU sample as the tracker uses it (the homing service hands these from the CAN thread
// to the tracker). Trivially copyable, fixed size.
struct AttitudeSample {
  // noexcept: the service's rings construct every slot up front (nothing here can throw).
  AttitudeSample() noexcept = default;
  std::int64_t t_ns = 0;                                             // sample time
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d rate_body_rad_s = Eigen::Vector3d::Zero();         // the gyro, body frame
};

}  // namespace ssl::tracking
