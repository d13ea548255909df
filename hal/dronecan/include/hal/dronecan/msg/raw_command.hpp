// uavcan.equipment.esc.RawCommand (1030): ESC setpoints, normalized int14, one per ESC index.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: `int14[<=20] cmd`, saturated; [-8192, 8191], negative = reverse; cmd[i] drives the
// ESC whose esc_index is i. The array is the last field, so on CAN it is tail-array
// optimised: no length prefix, the count is the payload length * 8 / 14.
struct RawCommand {
  static constexpr std::size_t kMaxCommands = 20;
  static constexpr std::int16_t kMin = -8192;
  static constexpr std::int16_t kMax = 8191;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.equipment.esc.RawCommand\nsaturated int14[<=20] cmd";
  static constexpr DataType kType{1030, 0x217F5C87D7EC951Dull, 35,
                                  "uavcan.equipment.esc.RawCommand"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  std::array<std::int16_t, kMaxCommands> cmd{};
  std::size_t count = 0;

  // Serialized bytes written to `out`, or kEncodeError if count > 20 or `out` is too small.
  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  // False if the length is not that of a whole number of int14 (<= 20) plus padding.
  static bool decode(std::span<const std::uint8_t> payload, RawCommand& out);
};

}  // namespace ssl::hal::dronecan::msg
