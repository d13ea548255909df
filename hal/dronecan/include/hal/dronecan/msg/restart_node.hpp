// uavcan.protocol.RestartNode (service 5): restart, if the request carries the magic number.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: uint40 magic_number (MAGIC_NUMBER = 0xACCE551B1E) --- bool ok.
struct RestartNode {
  static constexpr std::uint64_t kMagicNumber = 0xACCE551B1Eull;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.RestartNode\nsaturated uint40 magic_number\n---\nsaturated bool ok";
  static constexpr ServiceType kType{5, 0x569E05394A3017F0ull, 5, 1, "uavcan.protocol.RestartNode"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);
};

struct RestartNodeRequest {
  std::uint64_t magic_number = 0;  // saturated to 40 bits on the wire

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, RestartNodeRequest& out);  // 5 B
};

struct RestartNodeResponse {
  bool ok = false;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, RestartNodeResponse& out);  // 1 B
};

}  // namespace ssl::hal::dronecan::msg
