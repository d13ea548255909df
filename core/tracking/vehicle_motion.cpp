// motionBetween: the gyro's rotation (or the AHRS solutions'), the unmeasured translation.
#include "tracking/vehicle_motion.hpp"

#include <algorithm>

namespace ssl::tracking {

MotionDelta motionBetween(const AttitudeHistory& history, std::int64_t t0_ns, std::int64_t t1_ns,
                          double speed_sigma_m_s) noexcept {
  MotionDelta m;
  m.dt_s = std::max(0.0, 1e-9 * static_cast<double>(t1_ns - t0_ns));
  // The attitude change between the two frames from the gyro, integrated over the samples
  // between them. The AHRS's attitude solution carries white noise per sample (the simulated
  // one 0.46 degrees on the heading), so the difference of two solutions is off by ~0.65
  // degrees, 5-6 px at f = 500 px, every frame; the integrated gyro by ~0.01 degrees over
  // 50 ms (the simulator's gyro noise and bias). With the difference of solutions, the
  // predicted landmark fell 5-14 px from where it was detected at 9 m, 2-4 times the rotation
  // sigma (measured, auv-homing --lockstep), so that the tracker's support, which it measures
  // under the prediction, came and went with the landmark in view, and the controller read
  // the estimate as stale (frames with three landmarks in 100 s: 416 instead of 1123).
  // Without gyro samples back to t0 (at the start), the difference of the two solutions.
  if (history.gyroRotation(t0_ns, t1_ns, m.q_prev_curr)) {
    m.rotation_sigma_rad = 0.002 + 0.02 * m.dt_s;
  } else {
    const AttitudeSample* a0 = history.nearest(t0_ns);
    const AttitudeSample* a1 = history.nearest(t1_ns);
    if (a0 != nullptr && a1 != nullptr) {
      m.q_prev_curr = (a0->q_world_body.conjugate() * a1->q_world_body).normalized();
    }
    m.rotation_sigma_rad = 0.005 + 0.02 * m.dt_s;
  }
  // The horizontal motion is not measured, so it is zero with the configured speed
  // uncertainty.
  const double sigma = speed_sigma_m_s * m.dt_s;
  m.translation_sigma_m = Eigen::Vector3d(sigma, sigma, 0.5 * sigma);
  return m;
}

}  // namespace ssl::tracking
