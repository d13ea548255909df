// Serialization of uavcan.equipment.air_data.StaticPressure and StaticTemperature.
#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"

namespace ssl::hal::dronecan::msg {

std::size_t StaticPressure::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeFloat32(static_pressure_pa);
  w.writeFloat16(static_pressure_variance_pa2);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool StaticPressure::decode(std::span<const std::uint8_t> payload, StaticPressure& out) {
  if (payload.size() != kType.max_payload_bytes) return false;
  BitReader r(payload);
  out.static_pressure_pa = r.readFloat32();
  out.static_pressure_variance_pa2 = r.readFloat16();
  return !r.overflow();
}

std::size_t StaticTemperature::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeFloat16(static_temperature_k);
  w.writeFloat16(static_temperature_variance_k2);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool StaticTemperature::decode(std::span<const std::uint8_t> payload, StaticTemperature& out) {
  if (payload.size() != kType.max_payload_bytes) return false;
  BitReader r(payload);
  out.static_temperature_k = r.readFloat16();
  out.static_temperature_variance_k2 = r.readFloat16();
  return !r.overflow();
}

}  // namespace ssl::hal::dronecan::msg
