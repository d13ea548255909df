// Serialization of uavcan.protocol.GetNodeInfo and its nested Software- and HardwareVersion.
#include <algorithm>
#include <array>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/byte_array.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/hardware_version.hpp"
#include "hal/dronecan/msg/software_version.hpp"

namespace ssl::hal::dronecan::msg {

void SoftwareVersion::write(BitWriter& w) const {
  w.writeUnsigned(major, 8);
  w.writeUnsigned(minor, 8);
  w.writeUnsigned(optional_field_flags, 8);
  w.writeUnsigned(vcs_commit, 32);
  w.writeUnsigned(image_crc, 64);
}

bool SoftwareVersion::read(BitReader& r, SoftwareVersion& out) {
  out.major = static_cast<std::uint8_t>(r.readUnsigned(8));
  out.minor = static_cast<std::uint8_t>(r.readUnsigned(8));
  out.optional_field_flags = static_cast<std::uint8_t>(r.readUnsigned(8));
  out.vcs_commit = static_cast<std::uint32_t>(r.readUnsigned(32));
  out.image_crc = r.readUnsigned(64);
  return !r.overflow();
}

bool HardwareVersion::write(BitWriter& w) const {
  if (certificate_length > kMaxCertificate) return false;
  w.writeUnsigned(major, 8);
  w.writeUnsigned(minor, 8);
  for (const std::uint8_t b : unique_id) w.writeUnsigned(b, 8);  // static array: no length
  detail::writeByteArray<std::uint8_t>(w, {certificate_of_authenticity.data(), certificate_length},
                                       detail::arrayLengthBits(kMaxCertificate));
  return true;
}

bool HardwareVersion::read(BitReader& r, HardwareVersion& out) {
  out.major = static_cast<std::uint8_t>(r.readUnsigned(8));
  out.minor = static_cast<std::uint8_t>(r.readUnsigned(8));
  for (std::uint8_t& b : out.unique_id) b = static_cast<std::uint8_t>(r.readUnsigned(8));
  return detail::readByteArray(r, out.certificate_of_authenticity, out.certificate_length,
                               detail::arrayLengthBits(kMaxCertificate));
}

std::size_t GetNodeInfoRequest::encode(std::span<std::uint8_t> /*out*/) const { return 0; }

bool GetNodeInfoRequest::decode(std::span<const std::uint8_t> payload,
                                GetNodeInfoRequest& /*out*/) {
  return payload.empty();
}

bool GetNodeInfoResponse::setName(std::string_view n) {
  if (n.size() > kMaxName) return false;
  std::copy(n.begin(), n.end(), name.begin());
  name_length = n.size();
  return true;
}

// NodeStatus has its own byte-level codec; writing its bytes 8 bits at a time reproduces its
// bit stream exactly (and it starts the payload, byte-aligned, anyway).
std::size_t GetNodeInfoResponse::encode(std::span<std::uint8_t> out) const {
  if (name_length > kMaxName) return kEncodeError;
  std::array<std::uint8_t, NodeStatus::kType.max_payload_bytes> status_bytes{};
  if (status.encode(status_bytes) != status_bytes.size()) return kEncodeError;
  BitWriter w(out);
  for (const std::uint8_t b : status_bytes) w.writeUnsigned(b, 8);
  software_version.write(w);
  if (!hardware_version.write(w)) return kEncodeError;
  detail::writeByteArray<char>(w, {name.data(), name_length}, 0);  // tail array
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool GetNodeInfoResponse::decode(std::span<const std::uint8_t> payload, GetNodeInfoResponse& out) {
  BitReader r(payload);
  std::array<std::uint8_t, NodeStatus::kType.max_payload_bytes> status_bytes{};
  for (std::uint8_t& b : status_bytes) b = static_cast<std::uint8_t>(r.readUnsigned(8));
  if (r.overflow() || !NodeStatus::decode(status_bytes, out.status)) return false;
  if (!SoftwareVersion::read(r, out.software_version)) return false;
  if (!HardwareVersion::read(r, out.hardware_version)) return false;
  return detail::readTailByteArray(r, out.name, out.name_length);
}

}  // namespace ssl::hal::dronecan::msg
