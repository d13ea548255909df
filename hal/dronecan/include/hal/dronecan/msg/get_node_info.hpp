// uavcan.protocol.GetNodeInfo (service 1): a node's status, versions, unique id and name.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"
#include "hal/dronecan/msg/hardware_version.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/software_version.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: (empty request) --- NodeStatus status; SoftwareVersion software_version;
// HardwareVersion hardware_version; uint8[<=80] name (tail-array optimised: the rest of the
// payload). Longest response: 56 + 120 + 2192 + 640 bits = 376 bytes.
struct GetNodeInfo {
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.GetNodeInfo\n---\nuavcan.protocol.NodeStatus status\n"
      "uavcan.protocol.SoftwareVersion software_version\n"
      "uavcan.protocol.HardwareVersion hardware_version\nsaturated uint8[<=80] name";
  static constexpr ServiceType kType{1, 0xEE468A8121C46A9Eull, 0, 376,
                                     "uavcan.protocol.GetNodeInfo"};
  // One extension per nested field, in field order (spec: "hash extension algorithm").
  static_assert(
      extendSignature(extendSignature(extendSignature(dsdlSignature(kNormalizedDefinition),
                                                      NodeStatus::kType.signature),
                                      SoftwareVersion::kSignature),
                      HardwareVersion::kSignature) == kType.signature);
};

struct GetNodeInfoRequest {
  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;                 // 0 bytes
  static bool decode(std::span<const std::uint8_t> payload, GetNodeInfoRequest& out);  // 0 B
};

struct GetNodeInfoResponse {
  static constexpr std::size_t kMaxName = 80;

  NodeStatus status;
  SoftwareVersion software_version;
  HardwareVersion hardware_version;
  std::array<char, kMaxName> name{};  // reverse-domain, e.g. "org.ssl.auv"
  std::size_t name_length = 0;

  [[nodiscard]] std::string_view nameView() const { return {name.data(), name_length}; }
  bool setName(std::string_view n);  // false (and unchanged) if longer than 80

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, GetNodeInfoResponse& out);
};

}  // namespace ssl::hal::dronecan::msg
