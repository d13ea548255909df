// uavcan.equipment.air_data.StaticTemperature (1029): the pressure sensor's temperature.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL (4 bytes): float16 static_temperature [K]; float16 static_temperature_variance [K^2].
struct StaticTemperature {
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.air_data.StaticTemperature\nsaturated float16 static_temperature\n"
      "saturated float16 static_temperature_variance";
  static constexpr DataType kType{1029, 0x49272A6477D96271ull, 4,
                                  "uavcan.equipment.air_data.StaticTemperature"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  float static_temperature_k = 0.0f;
  float static_temperature_variance_k2 = 0.0f;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, StaticTemperature& out);
};

}  // namespace ssl::hal::dronecan::msg
