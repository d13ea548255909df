// Serialization of uavcan.equipment.esc.RawCommand and esc.Status.
#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"

namespace ssl::hal::dronecan::msg {

namespace {
constexpr unsigned kCmdBits = 14;
constexpr std::size_t kEscStatusBytes = 14;  // 110 bits
}  // namespace

std::size_t RawCommand::encode(std::span<std::uint8_t> out) const {
  if (count > kMaxCommands) return kEncodeError;
  BitWriter w(out);
  for (std::size_t i = 0; i < count; ++i) w.writeSignedSaturated(cmd[i], kCmdBits);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool RawCommand::decode(std::span<const std::uint8_t> payload, RawCommand& out) {
  // Tail array: as many int14 as fit; what is left must be the zero padding of the last byte.
  const std::size_t n = payload.size() * 8 / kCmdBits;
  if (n > kMaxCommands || (n * kCmdBits + 7) / 8 != payload.size()) return false;
  BitReader r(payload);
  out.count = n;
  for (std::size_t i = 0; i < n; ++i)
    out.cmd[i] = static_cast<std::int16_t>(r.readSigned(kCmdBits));
  return !r.overflow();
}

std::size_t EscStatus::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeUnsigned(error_count, 32);
  w.writeFloat16(voltage_v);
  w.writeFloat16(current_a);
  w.writeFloat16(temperature_k);
  w.writeSignedSaturated(rpm, 18);
  w.writeUnsignedSaturated(power_rating_pct, 7);
  w.writeUnsignedSaturated(esc_index, 5);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool EscStatus::decode(std::span<const std::uint8_t> payload, EscStatus& out) {
  if (payload.size() != kEscStatusBytes) return false;
  BitReader r(payload);
  out.error_count = static_cast<std::uint32_t>(r.readUnsigned(32));
  out.voltage_v = r.readFloat16();
  out.current_a = r.readFloat16();
  out.temperature_k = r.readFloat16();
  out.rpm = static_cast<std::int32_t>(r.readSigned(18));
  out.power_rating_pct = static_cast<std::uint8_t>(r.readUnsigned(7));
  out.esc_index = static_cast<std::uint8_t>(r.readUnsigned(5));
  return !r.overflow();
}

}  // namespace ssl::hal::dronecan::msg
