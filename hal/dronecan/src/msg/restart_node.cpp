// Serialization of uavcan.protocol.RestartNode.
#include "hal/dronecan/msg/restart_node.hpp"

#include "hal/dronecan/bit_stream.hpp"

namespace ssl::hal::dronecan::msg {

std::size_t RestartNodeRequest::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeUnsignedSaturated(magic_number, 40);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool RestartNodeRequest::decode(std::span<const std::uint8_t> payload, RestartNodeRequest& out) {
  if (payload.size() != RestartNode::kType.max_request_bytes) return false;
  BitReader r(payload);
  out.magic_number = r.readUnsigned(40);
  return !r.overflow();
}

std::size_t RestartNodeResponse::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeBool(ok);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool RestartNodeResponse::decode(std::span<const std::uint8_t> payload, RestartNodeResponse& out) {
  if (payload.size() != RestartNode::kType.max_response_bytes) return false;
  BitReader r(payload);
  out.ok = r.readBool();
  return !r.overflow();
}

}  // namespace ssl::hal::dronecan::msg
