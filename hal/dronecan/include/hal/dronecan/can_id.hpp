// The 29-bit CAN identifier of DroneCAN frames: build and parse (message, anonymous, service).
#pragma once

#include <cstdint>

namespace ssl::hal::dronecan {

// Specification 4.1 "ID field", from the most significant bit:
//   message:   priority(5) | message type id(16)                     | 0 | source node(7)
//   anonymous: priority(5) | discriminator(14) | type id low bits(2) | 0 | 0
//   service:   priority(5) | service type id(8) | request(1) | dest(7) | 1 | source node(7)
enum class TransferKind : std::uint8_t { kMessage, kAnonymous, kRequest, kResponse };

inline constexpr std::uint8_t kMaxPriority = 31;  // 0 is the highest priority
inline constexpr std::uint8_t kMaxNodeId = 127;

struct CanIdFields {
  TransferKind kind = TransferKind::kMessage;
  std::uint8_t priority = 0;
  std::uint16_t data_type_id = 0;  // anonymous: only the 2 low bits are on the wire
  std::uint8_t source_node_id = 0;
  std::uint8_t destination_node_id = 0;  // services only
  std::uint16_t discriminator = 0;       // anonymous only
};

constexpr std::uint32_t messageCanId(std::uint8_t priority, std::uint16_t type_id,
                                     std::uint8_t source_node_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) |
         (static_cast<std::uint32_t>(type_id) << 8) | (source_node_id & 0x7Fu);
}

constexpr std::uint32_t anonymousCanId(std::uint8_t priority, std::uint16_t discriminator,
                                       std::uint16_t type_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) |
         (static_cast<std::uint32_t>(discriminator & 0x3FFFu) << 10) |
         (static_cast<std::uint32_t>(type_id & 0x3u) << 8);
}

constexpr std::uint32_t serviceCanId(std::uint8_t priority, std::uint8_t service_type_id,
                                     bool request, std::uint8_t destination_node_id,
                                     std::uint8_t source_node_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) |
         (static_cast<std::uint32_t>(service_type_id) << 16) | (request ? 1u << 15 : 0u) |
         (static_cast<std::uint32_t>(destination_node_id & 0x7Fu) << 8) | (1u << 7) |
         (source_node_id & 0x7Fu);
}

constexpr CanIdFields parseCanId(std::uint32_t can_id) {
  CanIdFields f;
  f.priority = static_cast<std::uint8_t>((can_id >> 24) & 0x1Fu);
  f.source_node_id = static_cast<std::uint8_t>(can_id & 0x7Fu);
  if ((can_id & (1u << 7)) != 0) {
    f.kind = (can_id & (1u << 15)) != 0 ? TransferKind::kRequest : TransferKind::kResponse;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 16) & 0xFFu);
    f.destination_node_id = static_cast<std::uint8_t>((can_id >> 8) & 0x7Fu);
  } else if (f.source_node_id == 0) {
    f.kind = TransferKind::kAnonymous;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 8) & 0x3u);
    f.discriminator = static_cast<std::uint16_t>((can_id >> 10) & 0x3FFFu);
  } else {
    f.kind = TransferKind::kMessage;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 8) & 0xFFFFu);
  }
  return f;
}

}  // namespace ssl::hal::dronecan
