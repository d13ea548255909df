// Imu: decode, validate (finite, unit quaternion), renormalise, queue.
#include "hal/vehicle/imu.hpp"

#include <cmath>

#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"

namespace ssl::hal {

using dronecan::msg::AhrsSolution;
using dronecan::msg::RawImu;

namespace {
template <std::size_t N>
bool allFinite(const std::array<float, N>& v) {
  for (const float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
}  // namespace

Imu::Imu(dronecan::DroneCanNode& node, const ImuConfig& config)
    : config_(config), solution_check_(config.check), raw_check_(config.check) {
  if (config.use_solution) (void)node.subscribe(AhrsSolution::kType, *this);
  if (config.use_raw_imu) (void)node.subscribe(RawImu::kType, *this);
}

void Imu::push(const ImuSample& sample) {
  latest_ = sample;
  ++counters_.samples;
  if (size_ == kQueueCapacity) {  // keep the newest: the oldest is the least useful
    head_ = (head_ + 1) % kQueueCapacity;
    --size_;
    ++counters_.overflow;
  }
  queue_[(head_ + size_) % kQueueCapacity] = sample;
  ++size_;
}

bool Imu::pop(ImuSample& sample) {
  if (size_ == 0) return false;
  sample = queue_[head_];
  head_ = (head_ + 1) % kQueueCapacity;
  --size_;
  return true;
}

void Imu::onTransfer(const dronecan::RxTransfer& transfer) {
  if (config_.node_id != 0 && transfer.source_node_id != config_.node_id) {
    ++counters_.other_node;
    return;
  }
  ImuSample s;
  s.t_ns = transfer.t_ns;
  if (transfer.data_type_id == AhrsSolution::kType.id) {
    AhrsSolution m;
    if (!AhrsSolution::decode(transfer.payload, m)) {
      ++counters_.decode_errors;
      return;
    }
    const auto& q = m.orientation_xyzw;
    const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    // float16 keeps ~3 significant digits: a valid quaternion is within 1% of unit norm.
    if (!allFinite(q) || !allFinite(m.angular_velocity_rad_s) ||
        !allFinite(m.linear_acceleration_m_s2) || std::fabs(norm - 1.0f) > 0.01f) {
      ++counters_.invalid;
      return;
    }
    s.source = ImuSample::Source::kSolution;
    s.t_sensor_usec = m.timestamp_usec;
    s.has_attitude = true;
    for (std::size_t i = 0; i < 4; ++i) s.q_ned_body_xyzw[i] = q[i] / norm;
    s.angular_rate_body_rad_s = m.angular_velocity_rad_s;
    s.accel_body_m_s2 = m.linear_acceleration_m_s2;
    solution_check_.onReceived(transfer.t_ns);
  } else if (transfer.data_type_id == RawImu::kType.id) {
    RawImu m;
    if (!RawImu::decode(transfer.payload, m)) {
      ++counters_.decode_errors;
      return;
    }
    if (!allFinite(m.rate_gyro_latest_rad_s) || !allFinite(m.accelerometer_latest_m_s2)) {
      ++counters_.invalid;
      return;
    }
    s.source = ImuSample::Source::kRawImu;
    s.t_sensor_usec = m.timestamp_usec;
    s.angular_rate_body_rad_s = m.rate_gyro_latest_rad_s;
    s.accel_body_m_s2 = m.accelerometer_latest_m_s2;
    raw_check_.onReceived(transfer.t_ns);
  } else {
    return;
  }
  push(s);
}

}  // namespace ssl::hal
