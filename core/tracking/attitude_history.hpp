// AttitudeHistory: the last IMU samples, and the body's rotation between two times from them.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>

#include "tracking/attitude_sample.hpp"

namespace ssl::tracking {

// A fixed ring of the newest kCapacity attitude samples, pushed in time order (the newest
// overwrites the oldest once full). Allocates nothing; not thread-safe (the tracker thread
// owns it). Times are the samples' own: nothing here reads a clock.
class AttitudeHistory {
 public:
  // 128 samples: 1.28 s of a 100 Hz AHRS, far more than the time between two frames.
  static constexpr std::size_t kCapacity = 128;

  void push(const AttitudeSample& sample) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }
  // The i-th oldest sample, i < size().
  [[nodiscard]] const AttitudeSample& operator[](std::size_t i) const noexcept;

  // The sample nearest to t_ns (either one on a tie), or null when the history is empty.
  [[nodiscard]] const AttitudeSample* nearest(std::int64_t t_ns) const noexcept;

  // The body's rotation from t0 to t1 (body at t0 -> body at t1), integrating the gyro rates
  // of the samples: between two samples at the mean of their rates (trapezoid), after the
  // newest at its rate held; before t0 and after t1 nothing. False (q_prev_curr untouched)
  // when the history is empty or its oldest sample is after t0; identity when t1 <= t0.
  [[nodiscard]] bool gyroRotation(std::int64_t t0_ns, std::int64_t t1_ns,
                                  Eigen::Quaterniond& q_prev_curr) const noexcept;

 private:
  std::array<AttitudeSample, kCapacity> samples_{};
  std::size_t count_ = 0;
  std::size_t head_ = 0;  // where the next sample goes
};

}  // namespace ssl::tracking
