// Serialization of uavcan.protocol.NodeStatus and uavcan.protocol.debug.KeyValue.
#include <algorithm>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/node_status.hpp"

namespace ssl::hal::dronecan::msg {

std::size_t NodeStatus::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeUnsigned(uptime_sec, 32);
  w.writeUnsignedSaturated(static_cast<std::uint8_t>(health), 2);
  w.writeUnsignedSaturated(static_cast<std::uint8_t>(mode), 3);
  w.writeUnsignedSaturated(sub_mode, 3);
  w.writeUnsigned(vendor_specific_status_code, 16);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool NodeStatus::decode(std::span<const std::uint8_t> payload, NodeStatus& out) {
  if (payload.size() != kType.max_payload_bytes) return false;
  BitReader r(payload);
  out.uptime_sec = static_cast<std::uint32_t>(r.readUnsigned(32));
  out.health = static_cast<NodeHealth>(r.readUnsigned(2));
  out.mode = static_cast<NodeMode>(r.readUnsigned(3));
  out.sub_mode = static_cast<std::uint8_t>(r.readUnsigned(3));
  out.vendor_specific_status_code = static_cast<std::uint16_t>(r.readUnsigned(16));
  return !r.overflow();
}

bool KeyValue::setKey(std::string_view k) {
  if (k.size() > kMaxKey) return false;
  std::copy(k.begin(), k.end(), key.begin());
  key_length = k.size();
  return true;
}

std::size_t KeyValue::encode(std::span<std::uint8_t> out) const {
  if (key_length > kMaxKey) return kEncodeError;
  BitWriter w(out);
  w.writeFloat32(value);
  for (std::size_t i = 0; i < key_length; ++i) {
    w.writeUnsigned(static_cast<std::uint8_t>(key[i]), 8);  // tail array: no length
  }
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool KeyValue::decode(std::span<const std::uint8_t> payload, KeyValue& out) {
  if (payload.size() < 4 || payload.size() > kType.max_payload_bytes) return false;
  BitReader r(payload);
  out.value = r.readFloat32();
  out.key_length = payload.size() - 4;
  for (std::size_t i = 0; i < out.key_length; ++i) {
    out.key[i] = static_cast<char>(r.readUnsigned(8));
  }
  return !r.overflow();
}

}  // namespace ssl::hal::dronecan::msg
