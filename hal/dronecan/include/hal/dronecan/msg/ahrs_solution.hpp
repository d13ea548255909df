// uavcan.equipment.ahrs.Solution (1000): attitude quaternion, angular rate, acceleration.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"
#include "hal/dronecan/msg/timestamp.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: Timestamp; float16[4] orientation_xyzw; void4; float16[<=9] orientation_covariance;
// float16[3] angular_velocity [rad/s]; void4; float16[<=9] angular_velocity_covariance;
// float16[3] linear_acceleration [m/s^2]; float16[<=9] linear_acceleration_covariance (the
// last: tail-array optimised). Frames (spec 5): body X forward, Y right, Z down; the
// quaternion rotates body to NED, coefficients in X, Y, Z, W order.
struct AhrsSolution {
  static constexpr std::size_t kMaxCovariance = 9;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.ahrs.Solution\nuavcan.Timestamp timestamp\n"
      "saturated float16[4] orientation_xyzw\nvoid4\n"
      "saturated float16[<=9] orientation_covariance\nsaturated float16[3] angular_velocity\n"
      "void4\nsaturated float16[<=9] angular_velocity_covariance\n"
      "saturated float16[3] linear_acceleration\n"
      "saturated float16[<=9] linear_acceleration_covariance";
  static constexpr DataType kType{1000, 0x72A63A3C6F41FA9Bull, 83,
                                  "uavcan.equipment.ahrs.Solution"};
  static_assert(extendSignature(dsdlSignature(kNormalizedDefinition), Timestamp::kSignature) ==
                kType.signature);

  struct Covariance {
    std::array<float, kMaxCovariance> value{};
    std::size_t count = 0;
  };

  std::uint64_t timestamp_usec = 0;  // sender's clock; 0 = unknown
  std::array<float, 4> orientation_xyzw{0.0f, 0.0f, 0.0f, 1.0f};
  Covariance orientation_covariance;
  std::array<float, 3> angular_velocity_rad_s{};
  Covariance angular_velocity_covariance;
  std::array<float, 3> linear_acceleration_m_s2{};
  Covariance linear_acceleration_covariance;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, AhrsSolution& out);
};

}  // namespace ssl::hal::dronecan::msg
