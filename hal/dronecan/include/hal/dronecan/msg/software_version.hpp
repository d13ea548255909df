// uavcan.protocol.SoftwareVersion: the nested firmware version of GetNodeInfo's response.
#pragma once

#include <cstdint>
#include <string_view>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL (120 bits): uint8 major; uint8 minor; uint8 optional_field_flags; uint32 vcs_commit;
// uint64 image_crc. vcs_commit and image_crc mean something only when their flag is set.
struct SoftwareVersion {
  static constexpr std::uint8_t kOptionalFieldFlagVcsCommit = 1;
  static constexpr std::uint8_t kOptionalFieldFlagImageCrc = 2;
  static constexpr unsigned kBits = 120;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.SoftwareVersion\nsaturated uint8 major\nsaturated uint8 minor\n"
      "saturated uint8 optional_field_flags\nsaturated uint32 vcs_commit\n"
      "saturated uint64 image_crc";
  static constexpr std::uint64_t kSignature = 0xDD46FD376527FEA1ull;
  static_assert(dsdlSignature(kNormalizedDefinition) == kSignature);

  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t optional_field_flags = 0;
  std::uint32_t vcs_commit = 0;
  std::uint64_t image_crc = 0;

  void write(BitWriter& w) const;
  static bool read(BitReader& r, SoftwareVersion& out);  // false: payload too short
};

}  // namespace ssl::hal::dronecan::msg
