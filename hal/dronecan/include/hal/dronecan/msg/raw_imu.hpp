// uavcan.equipment.ahrs.RawIMU (1003): gyro and accelerometer, latest and integrated.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"
#include "hal/dronecan/msg/timestamp.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: Timestamp; float32 integration_interval [s]; float16[3] rate_gyro_latest [rad/s];
// float32[3] rate_gyro_integral [rad]; float16[3] accelerometer_latest [m/s^2];
// float32[3] accelerometer_integral [m/s]; float16[<=36] covariance (tail-array optimised).
// Body frame X forward, Y right, Z down.
struct RawImu {
  static constexpr std::size_t kMaxCovariance = 36;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.ahrs.RawIMU\nuavcan.Timestamp timestamp\n"
      "saturated float32 integration_interval\nsaturated float16[3] rate_gyro_latest\n"
      "saturated float32[3] rate_gyro_integral\nsaturated float16[3] accelerometer_latest\n"
      "saturated float32[3] accelerometer_integral\nsaturated float16[<=36] covariance";
  static constexpr DataType kType{1003, 0x8280632C40E574B5ull, 119, "uavcan.equipment.ahrs.RawIMU"};
  static_assert(extendSignature(dsdlSignature(kNormalizedDefinition), Timestamp::kSignature) ==
                kType.signature);

  std::uint64_t timestamp_usec = 0;
  float integration_interval_s = 0.0f;
  std::array<float, 3> rate_gyro_latest_rad_s{};
  std::array<float, 3> rate_gyro_integral_rad{};
  std::array<float, 3> accelerometer_latest_m_s2{};
  std::array<float, 3> accelerometer_integral_m_s{};
  std::array<float, kMaxCovariance> covariance{};
  std::size_t covariance_count = 0;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, RawImu& out);
};

}  // namespace ssl::hal::dronecan::msg
