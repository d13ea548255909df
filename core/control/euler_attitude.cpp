// attitudeOf: ZYX Euler angles of a body -> NED quaternion, with the body rates.
#include "control/euler_attitude.hpp"

#include <algorithm>
#include <cmath>

namespace ssl::control {

Attitude attitudeOf(const Eigen::Quaterniond& q, const Eigen::Vector3d& rate_body_rad_s,
                    std::int64_t t_ns) noexcept {
  Attitude a;
  // ZYX Euler angles of body -> NED.
  a.yaw_rad = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                         1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  a.pitch_rad = std::asin(std::clamp(2.0 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
  a.roll_rad = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()),
                          1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  // Body rates as Euler rates (see the header).
  a.roll_rate_rad_s = rate_body_rad_s.x();
  a.pitch_rate_rad_s = rate_body_rad_s.y();
  a.yaw_rate_rad_s = rate_body_rad_s.z();
  a.t_ns = t_ns;
  return a;
}

}  // namespace ssl::control
