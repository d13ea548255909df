// uavcan.protocol.debug.KeyValue (16370): a named float; carries the collision sensor's ADC.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: float32 value; uint8[<=58] key (tail-array optimised: the key is the rest of the
// payload). A key of at most 3 characters keeps the transfer in a single frame (4 + 3 bytes).
struct KeyValue {
  static constexpr std::size_t kMaxKey = 58;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.debug.KeyValue\nsaturated float32 value\nsaturated uint8[<=58] key";
  static constexpr DataType kType{16370, 0xE02F25D6E0C98AE0ull, 62,
                                  "uavcan.protocol.debug.KeyValue"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  float value = 0.0f;
  std::array<char, kMaxKey> key{};
  std::size_t key_length = 0;

  [[nodiscard]] std::string_view keyView() const { return {key.data(), key_length}; }
  bool setKey(std::string_view k);  // false if longer than 58

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, KeyValue& out);  // >= 4 B
};

}  // namespace ssl::hal::dronecan::msg
