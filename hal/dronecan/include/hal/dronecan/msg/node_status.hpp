// uavcan.protocol.NodeStatus (341): the heartbeat every node broadcasts at least once a second.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

enum class NodeHealth : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
enum class NodeMode : std::uint8_t {
  kOperational = 0,
  kInitialization = 1,
  kMaintenance = 2,
  kSoftwareUpdate = 3,
  kOffline = 7
};

// DSDL (7 bytes): uint32 uptime_sec; uint2 health; uint3 mode; uint3 sub_mode;
// uint16 vendor_specific_status_code. Constants: MAX_BROADCASTING_PERIOD_MS = 1000,
// OFFLINE_TIMEOUT_MS = 3000 (a node silent that long is offline).
struct NodeStatus {
  static constexpr std::int64_t kMaxBroadcastingPeriodNs = 1'000'000'000;
  static constexpr std::int64_t kOfflineTimeoutNs = 3'000'000'000;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.NodeStatus\nsaturated uint32 uptime_sec\nsaturated uint2 health\n"
      "saturated uint3 mode\nsaturated uint3 sub_mode\n"
      "saturated uint16 vendor_specific_status_code";
  static constexpr DataType kType{341, 0x0F0868D0C1A7C6F1ull, 7, "uavcan.protocol.NodeStatus"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  std::uint32_t uptime_sec = 0;
  NodeHealth health = NodeHealth::kOk;
  NodeMode mode = NodeMode::kOperational;
  std::uint8_t sub_mode = 0;  // 0..7
  std::uint16_t vendor_specific_status_code = 0;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, NodeStatus& out);  // exactly 7 B
};

}  // namespace ssl::hal::dronecan::msg
