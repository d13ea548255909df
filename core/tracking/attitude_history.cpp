// AttitudeHistory: the ring of IMU samples and the gyro integration over it.
#include "tracking/attitude_history.hpp"

#include <algorithm>

namespace ssl::tracking {

void AttitudeHistory::push(const AttitudeSample& sample) noexcept {
  samples_[head_] = sample;
  head_ = (head_ + 1) % samples_.size();
  count_ = std::min(count_ + 1, samples_.size());
}

const AttitudeSample& AttitudeHistory::operator[](std::size_t i) const noexcept {
  const std::size_t size = samples_.size();
  return samples_[(head_ + size - count_ + i) % size];
}

const AttitudeSample* AttitudeHistory::nearest(std::int64_t t_ns) const noexcept {
  // In storage order, not time order: [0, count_) holds exactly the samples either way, and
  // on a tie the first one met wins (kept as it was in the service, for identical results).
  const AttitudeSample* best = nullptr;
  std::int64_t best_dt = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const AttitudeSample& a = samples_[i];
    const std::int64_t dt = a.t_ns > t_ns ? a.t_ns - t_ns : t_ns - a.t_ns;
    if (best == nullptr || dt < best_dt) {
      best = &a;
      best_dt = dt;
    }
  }
  return best;
}

bool AttitudeHistory::gyroRotation(std::int64_t t0_ns, std::int64_t t1_ns,
                                   Eigen::Quaterniond& q_prev_curr) const noexcept {
  // The samples in time order: the oldest is count_ behind the head.
  const std::size_t size = samples_.size();
  const std::size_t first = (head_ + size - count_) % size;
  if (count_ == 0 || samples_[first].t_ns > t0_ns) return false;
  q_prev_curr = Eigen::Quaterniond::Identity();
  for (std::size_t n = 0; n < count_; ++n) {
    const AttitudeSample& a = samples_[(first + n) % size];
    const bool last = n + 1 == count_;
    const AttitudeSample* next = last ? nullptr : &samples_[(first + n + 1) % size];
    // [a.t_ns, next's) at the mean of the two rates (trapezoid); after the newest sample,
    // its rate held.
    const std::int64_t end_ns = last ? t1_ns : next->t_ns;
    const std::int64_t from = std::max(a.t_ns, t0_ns);
    const std::int64_t to = std::min(end_ns, t1_ns);
    if (to <= from) continue;
    const Eigen::Vector3d w =
        last ? a.rate_body_rad_s
             : Eigen::Vector3d(0.5 * (a.rate_body_rad_s + next->rate_body_rad_s));
    const Eigen::Vector3d angle = w * (1e-9 * static_cast<double>(to - from));
    const double theta = angle.norm();
    if (theta > 0.0) {
      q_prev_curr = q_prev_curr * Eigen::Quaterniond(Eigen::AngleAxisd(theta, angle / theta));
    }
  }
  q_prev_curr.normalize();
  return true;
}

}  // namespace ssl::tracking
