// Serialization of uavcan.protocol.dynamic_node_id.Allocation.
#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/byte_array.hpp"
#include "hal/dronecan/msg/node_id_allocation.hpp"

namespace ssl::hal::dronecan::msg {

std::size_t NodeIdAllocation::encode(std::span<std::uint8_t> out) const {
  if (unique_id_length > kMaxUniqueId) return kEncodeError;
  BitWriter w(out);
  w.writeUnsignedSaturated(node_id, 7);
  w.writeBool(first_part_of_unique_id);
  detail::writeByteArray<std::uint8_t>(w, {unique_id.data(), unique_id_length}, 0);  // tail
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool NodeIdAllocation::decode(std::span<const std::uint8_t> payload, NodeIdAllocation& out) {
  BitReader r(payload);
  out.node_id = static_cast<std::uint8_t>(r.readUnsigned(7));
  out.first_part_of_unique_id = r.readBool();
  if (r.overflow()) return false;
  return detail::readTailByteArray(r, out.unique_id, out.unique_id_length);
}

}  // namespace ssl::hal::dronecan::msg
