// uavcan.protocol.dynamic_node_id.Allocation (1): dynamic node id allocation (spec 6.4).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: uint7 node_id; bool first_part_of_unique_id; uint8[<=16] unique_id (tail-array
// optimised). An anonymous allocatee sends at most 6 bytes of its unique id per request (an
// anonymous transfer is one frame); the allocator answers with the whole id and the node id.
struct NodeIdAllocation {
  static constexpr std::uint16_t kMaxRequestPeriodMs = 1000;  // may be exceeded
  static constexpr std::uint16_t kMinRequestPeriodMs = 600;   // may be exceeded
  static constexpr std::uint16_t kMaxFollowupDelayMs = 400;
  static constexpr std::uint16_t kMinFollowupDelayMs = 0;
  static constexpr std::uint16_t kFollowupTimeoutMs = 500;
  static constexpr std::uint8_t kMaxLengthOfUniqueIdInRequest = 6;
  static constexpr std::uint8_t kAnyNodeId = 0;  // the allocatee has no preference
  static constexpr std::size_t kMaxUniqueId = 16;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.dynamic_node_id.Allocation\nsaturated uint7 node_id\n"
      "saturated bool first_part_of_unique_id\nsaturated uint8[<=16] unique_id";
  static constexpr DataType kType{1, 0x0B2A812620A11D40ull, 17,
                                  "uavcan.protocol.dynamic_node_id.Allocation"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);

  std::uint8_t node_id = kAnyNodeId;  // 0..127, saturated on the wire
  bool first_part_of_unique_id = false;
  std::array<std::uint8_t, kMaxUniqueId> unique_id{};
  std::size_t unique_id_length = 0;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, NodeIdAllocation& out);
};

}  // namespace ssl::hal::dronecan::msg
