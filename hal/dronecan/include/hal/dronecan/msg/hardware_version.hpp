// uavcan.protocol.HardwareVersion: the nested board version and unique id of GetNodeInfo.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: uint8 major; uint8 minor; uint8[16] unique_id; uint8[<=255]
// certificate_of_authenticity. Always nested (never the tail of a top-level type), so the
// certificate keeps its 8-bit length prefix: 152 bits + 8 per certificate byte.
struct HardwareVersion {
  static constexpr std::size_t kUniqueIdLength = 16;
  static constexpr std::size_t kMaxCertificate = 255;
  static constexpr unsigned kMaxBits = 8 + 8 + 128 + 8 + 8 * kMaxCertificate;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.HardwareVersion\nsaturated uint8 major\nsaturated uint8 minor\n"
      "saturated uint8[16] unique_id\nsaturated uint8[<=255] certificate_of_authenticity";
  static constexpr std::uint64_t kSignature = 0x0AD5C4C933F4A0C4ull;
  static_assert(dsdlSignature(kNormalizedDefinition) == kSignature);

  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::array<std::uint8_t, kUniqueIdLength> unique_id{};  // all zeros: unknown
  std::array<std::uint8_t, kMaxCertificate> certificate_of_authenticity{};
  std::size_t certificate_length = 0;

  bool write(BitWriter& w) const;                        // false: certificate_length beyond 255
  static bool read(BitReader& r, HardwareVersion& out);  // false: payload too short
};

}  // namespace ssl::hal::dronecan::msg
