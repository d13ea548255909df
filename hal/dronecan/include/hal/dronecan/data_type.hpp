// DataType: what a DroneCAN receiver and sender need to know about a message type.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ssl::hal::dronecan {

// What a message's encode() returns when it cannot serialize (buffer too small, a count
// beyond the array's capacity). 0 is a valid length: an empty RawCommand has no bytes.
inline constexpr std::size_t kEncodeError = ~std::size_t{0};

struct DataType {
  std::uint16_t id = 0;               // message type id (0..65535; vendor range 20000..20999)
  std::uint64_t signature = 0;        // data type signature: seeds the transfer CRC
  std::size_t max_payload_bytes = 0;  // longest serialized form (with the tail array full)
  const char* name = "";              // full DSDL name, for logs and reports
};

// A service type: one signature for the pair, a request and a response of their own lengths.
// Service type ids are 0..255 (spec 4.1), carried in 8 bits of the CAN id.
struct ServiceType {
  std::uint8_t id = 0;
  std::uint64_t signature = 0;
  std::size_t max_request_bytes = 0;   // longest serialized request (tail array full)
  std::size_t max_response_bytes = 0;  // longest serialized response
  const char* name = "";
};

}  // namespace ssl::hal::dronecan
