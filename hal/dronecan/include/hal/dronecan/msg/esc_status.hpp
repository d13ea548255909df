// uavcan.equipment.esc.Status (1034): what each ESC reports back (voltage, current, rpm...).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL (110 bits, 14 bytes): uint32 error_count, float16 voltage [V], float16 current [A],
// float16 temperature [K], int18 rpm, uint7 power_rating_pct, uint5 esc_index.
struct EscStatus {
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.esc.Status\nsaturated uint32 error_count\nsaturated float16 voltage\n"
      "saturated float16 current\nsaturated float16 temperature\nsaturated int18 rpm\n"
      "saturated uint7 power_rating_pct\nsaturated uint5 esc_index";
  static constexpr DataType kType{1034, 0xA9AF28AEA2FBB254ull, 14, "uavcan.equipment.esc.Status"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  std::uint32_t error_count = 0;
  float voltage_v = 0.0f;
  float current_a = 0.0f;
  float temperature_k = 0.0f;
  std::int32_t rpm = 0;
  std::uint8_t power_rating_pct = 0;  // 0..127
  std::uint8_t esc_index = 0;         // 0..31

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, EscStatus& out);  // exactly 14 B
};

}  // namespace ssl::hal::dronecan::msg
