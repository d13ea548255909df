// encodeTransfer / encodeServiceTransfer: split one transfer into CAN frames (single- or
// multi-frame).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_frame.hpp"

namespace ssl::hal::dronecan {

struct MessageHeader {
  std::uint8_t priority = 16;  // 0 (highest) .. 31
  std::uint16_t data_type_id = 0;
  std::uint64_t data_type_signature = 0;
  std::uint8_t source_node_id = 0;  // 1..127 (we never send anonymous transfers)
  std::uint8_t transfer_id = 0;     // 0..31
};

// A service request or response. A response goes back to the requester with the request's
// transfer id and priority (spec 4.1: that is how the client matches it).
struct ServiceHeader {
  std::uint8_t priority = 16;
  std::uint8_t service_type_id = 0;
  std::uint64_t data_type_signature = 0;
  std::uint8_t source_node_id = 0;       // 1..127
  std::uint8_t destination_node_id = 0;  // 1..127
  bool request = false;
  std::uint8_t transfer_id = 0;  // 0..31
};

// Payload bytes per frame: 8 data bytes minus the tail byte.
inline constexpr std::size_t kBytesPerFrame = 7;

// Frames needed for a payload: one if it fits in 7 bytes, else ceil((n + 2 CRC bytes) / 7).
constexpr std::size_t framesForPayload(std::size_t payload_bytes) {
  return payload_bytes <= kBytesPerFrame
             ? 1
             : (payload_bytes + 2 + kBytesPerFrame - 1) / kBytesPerFrame;
}

// Writes the frames of one transfer into `out` (all stamped t_ns) and returns how many; 0
// if `out` is too small or the header is invalid (source node 0 or > 127, priority > 31,
// transfer id > 31). Multi-frame transfers begin with the transfer CRC (little-endian),
// seeded with the signature; every frame but the last carries 7 payload bytes.
std::size_t encodeTransfer(const MessageHeader& header, std::span<const std::uint8_t> payload,
                           std::span<CanFrame> out, std::int64_t t_ns = 0);
// The same for a service transfer; 0 also when the destination is 0 or > 127.
std::size_t encodeServiceTransfer(const ServiceHeader& header,
                                  std::span<const std::uint8_t> payload, std::span<CanFrame> out,
                                  std::int64_t t_ns = 0);

}  // namespace ssl::hal::dronecan
