// motionBetween: the vehicle's motion between two frame times, from the attitude history.
#pragma once

#include <cstdint>

#include "tracking/attitude_history.hpp"
#include "tracking/motion_delta.hpp"

namespace ssl::tracking {

// The MotionDelta the tracker predicts with from t0 to t1 (dt_s = max(0, t1 - t0)):
//  - rotation: the integrated gyro (AttitudeHistory::gyroRotation), 1-sigma 0.002 rad +
//    0.02 rad/s x dt; when the history does not reach back to t0 (at the start), the
//    difference of the AHRS solutions nearest to t0 and t1, 1-sigma 0.005 rad + 0.02 rad/s x
//    dt (identity with an empty history);
//  - translation: not measured, so zero, with speed_sigma_m_s x dt 1-sigma on each
//    horizontal axis and half that vertically.
[[nodiscard]] MotionDelta motionBetween(const AttitudeHistory& history, std::int64_t t0_ns,
                                        std::int64_t t1_ns, double speed_sigma_m_s) noexcept;

}  // namespace ssl::tracking
