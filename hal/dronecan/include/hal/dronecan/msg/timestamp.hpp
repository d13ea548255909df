// uavcan.Timestamp: the nested 56-bit microsecond timestamp of the sender's clock.
#pragma once

#include <cstdint>

#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: `truncated uint56 usec` (0 = unknown). Nested in ahrs.Solution and ahrs.RawIMU;
// its signature extends theirs.
struct Timestamp {
  static constexpr std::uint64_t kSignature = 0x05BD0B5C81087E0Dull;
  static_assert(dsdlSignature("uavcan.Timestamp\ntruncated uint56 usec") == kSignature);
  static constexpr unsigned kBits = 56;
};

}  // namespace ssl::hal::dronecan::msg
