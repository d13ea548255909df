// TransferCrc: the CRC of DroneCAN multi-frame transfers (CRC-16-CCITT-FALSE).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace ssl::hal::dronecan {

// Specification 4.1 "Transfer CRC": poly 0x1021, init 0xFFFF, not reflected, no output XOR
// (check value of "123456789": 0x29B1). The input is the data type signature (8 bytes,
// little-endian) followed by the payload, so a receiver that decodes with another version of
// the type rejects the transfer.
class TransferCrc {
 public:
  constexpr TransferCrc() = default;

  // A CRC already fed with the 8 signature bytes: the per-type starting value.
  static constexpr TransferCrc seeded(std::uint64_t data_type_signature) {
    TransferCrc crc;
    for (int i = 0; i < 8; ++i) {
      crc.add(static_cast<std::uint8_t>(data_type_signature >> (8 * i)));
    }
    return crc;
  }

  // Byte-at-a-time with a 256-entry table (the bitwise form of the specification's
  // reference code, unrolled at compile time): a RawCommand CRC costs ~22 lookups.
  constexpr void add(std::uint8_t byte) {
    value_ = static_cast<std::uint16_t>((value_ << 8) ^ kTable[((value_ >> 8) ^ byte) & 0xFFu]);
  }
  constexpr void add(std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t b : bytes) add(b);
  }
  [[nodiscard]] constexpr std::uint16_t value() const { return value_; }

 private:
  static constexpr std::array<std::uint16_t, 256> kTable = [] {
    std::array<std::uint16_t, 256> t{};
    for (unsigned i = 0; i < 256; ++i) {
      auto v = static_cast<std::uint16_t>(i << 8);
      for (int bit = 0; bit < 8; ++bit) {
        v = (v & 0x8000u) != 0 ? static_cast<std::uint16_t>((v << 1) ^ 0x1021u)
                               : static_cast<std::uint16_t>(v << 1);
      }
      t[i] = v;
    }
    return t;
  }();
  std::uint16_t value_ = 0xFFFFu;
};

}  // namespace ssl::hal::dronecan
