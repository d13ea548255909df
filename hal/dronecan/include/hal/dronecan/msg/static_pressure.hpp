// uavcan.equipment.air_data.StaticPressure (1028): absolute pressure, used for depth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL (6 bytes): float32 static_pressure [Pa]; float16 static_pressure_variance [Pa^2].
// Meant for air, but it is the standard absolute-pressure message and what pressure sensor
// nodes (AP_Periph's barometer) send; a water pressure sensor speaks it the same way.
struct StaticPressure {
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.air_data.StaticPressure\nsaturated float32 static_pressure\n"
      "saturated float16 static_pressure_variance";
  static constexpr DataType kType{1028, 0xCDC7C43412BDC89Aull, 6,
                                  "uavcan.equipment.air_data.StaticPressure"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  float static_pressure_pa = 0.0f;
  float static_pressure_variance_pa2 = 0.0f;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, StaticPressure& out);  // exactly 6 B
};

}  // namespace ssl::hal::dronecan::msg
