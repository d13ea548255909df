// Serialization of uavcan.equipment.ahrs.Solution and ahrs.RawIMU.
#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"

namespace ssl::hal::dronecan::msg {

namespace {

constexpr unsigned kCovLenBits = 4;  // ceil(log2(9 + 1))

void writeCovariance(BitWriter& w, const AhrsSolution::Covariance& c, bool tail_array) {
  if (!tail_array) w.writeUnsigned(c.count, kCovLenBits);
  for (std::size_t i = 0; i < c.count; ++i) w.writeFloat16(c.value[i]);
}

bool readCovariance(BitReader& r, AhrsSolution::Covariance& c) {
  c.count = static_cast<std::size_t>(r.readUnsigned(kCovLenBits));
  if (c.count > AhrsSolution::kMaxCovariance) return false;
  for (std::size_t i = 0; i < c.count; ++i) c.value[i] = r.readFloat16();
  return !r.overflow();
}

// Tail array of float16: the rest of the payload, whole items, then less than a byte of pad.
bool readTailFloat16(BitReader& r, float* out, std::size_t max_items, std::size_t& count) {
  const std::size_t left = r.bitsLeft();
  count = left / 16;
  if (count > max_items || left - count * 16 >= 8) return false;
  for (std::size_t i = 0; i < count; ++i) out[i] = r.readFloat16();
  return !r.overflow();
}

}  // namespace

std::size_t AhrsSolution::encode(std::span<std::uint8_t> out) const {
  if (orientation_covariance.count > kMaxCovariance ||
      angular_velocity_covariance.count > kMaxCovariance ||
      linear_acceleration_covariance.count > kMaxCovariance) {
    return kEncodeError;
  }
  BitWriter w(out);
  w.writeUnsigned(timestamp_usec, Timestamp::kBits);  // truncated
  for (const float q : orientation_xyzw) w.writeFloat16(q);
  w.writeVoid(4);
  writeCovariance(w, orientation_covariance, false);
  for (const float v : angular_velocity_rad_s) w.writeFloat16(v);
  w.writeVoid(4);
  writeCovariance(w, angular_velocity_covariance, false);
  for (const float a : linear_acceleration_m_s2) w.writeFloat16(a);
  writeCovariance(w, linear_acceleration_covariance, true);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool AhrsSolution::decode(std::span<const std::uint8_t> payload, AhrsSolution& out) {
  BitReader r(payload);
  out.timestamp_usec = r.readUnsigned(Timestamp::kBits);
  for (float& q : out.orientation_xyzw) q = r.readFloat16();
  r.skip(4);
  if (!readCovariance(r, out.orientation_covariance)) return false;
  for (float& v : out.angular_velocity_rad_s) v = r.readFloat16();
  r.skip(4);
  if (!readCovariance(r, out.angular_velocity_covariance)) return false;
  for (float& a : out.linear_acceleration_m_s2) a = r.readFloat16();
  if (r.overflow()) return false;
  return readTailFloat16(r, out.linear_acceleration_covariance.value.data(), kMaxCovariance,
                         out.linear_acceleration_covariance.count);
}

std::size_t RawImu::encode(std::span<std::uint8_t> out) const {
  if (covariance_count > kMaxCovariance) return kEncodeError;
  BitWriter w(out);
  w.writeUnsigned(timestamp_usec, Timestamp::kBits);
  w.writeFloat32(integration_interval_s);
  for (const float v : rate_gyro_latest_rad_s) w.writeFloat16(v);
  for (const float v : rate_gyro_integral_rad) w.writeFloat32(v);
  for (const float v : accelerometer_latest_m_s2) w.writeFloat16(v);
  for (const float v : accelerometer_integral_m_s) w.writeFloat32(v);
  for (std::size_t i = 0; i < covariance_count; ++i) w.writeFloat16(covariance[i]);  // tail
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool RawImu::decode(std::span<const std::uint8_t> payload, RawImu& out) {
  BitReader r(payload);
  out.timestamp_usec = r.readUnsigned(Timestamp::kBits);
  out.integration_interval_s = r.readFloat32();
  for (float& v : out.rate_gyro_latest_rad_s) v = r.readFloat16();
  for (float& v : out.rate_gyro_integral_rad) v = r.readFloat32();
  for (float& v : out.accelerometer_latest_m_s2) v = r.readFloat16();
  for (float& v : out.accelerometer_integral_m_s) v = r.readFloat32();
  if (r.overflow()) return false;
  return readTailFloat16(r, out.covariance.data(), kMaxCovariance, out.covariance_count);
}

}  // namespace ssl::hal::dronecan::msg
