// TailByte: the last data byte of every DroneCAN frame (start, end, toggle, transfer id).
#pragma once

#include <cstdint>

namespace ssl::hal::dronecan {

// Specification 4.1 "Payload", from the most significant bit: start of transfer(1),
// end of transfer(1), toggle(1), transfer id(5). A single-frame transfer has start = end = 1
// and toggle = 0; a multi-frame transfer starts with toggle 0 and alternates.
struct TailByte {
  bool start = true;
  bool end = true;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  // 0..31

  [[nodiscard]] constexpr std::uint8_t pack() const {
    return static_cast<std::uint8_t>((start ? 0x80u : 0u) | (end ? 0x40u : 0u) |
                                     (toggle ? 0x20u : 0u) | (transfer_id & 0x1Fu));
  }
  static constexpr TailByte parse(std::uint8_t byte) {
    return TailByte{(byte & 0x80u) != 0, (byte & 0x40u) != 0, (byte & 0x20u) != 0,
                    static_cast<std::uint8_t>(byte & 0x1Fu)};
  }
};

inline constexpr std::uint8_t kTransferIdModulo = 32;

// Spec 4.1 "Transfer ID comparison": increments needed to go from a to b (0..31).
constexpr std::uint8_t transferIdForwardDistance(std::uint8_t a, std::uint8_t b) {
  return static_cast<std::uint8_t>((b - a + kTransferIdModulo) % kTransferIdModulo);
}

}  // namespace ssl::hal::dronecan
