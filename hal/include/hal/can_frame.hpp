// CanFrame: one classic CAN 2.0 frame as a fixed-size value type (no heap, trivially copyable).
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>

namespace ssl::hal {

struct CanFrame {
  static constexpr std::uint32_t kStdIdMask = 0x7FFu;       // 11-bit identifier
  static constexpr std::uint32_t kExtIdMask = 0x1FFFFFFFu;  // 29-bit identifier
  static constexpr std::uint8_t kMaxDlc = 8;

  // Flag bits (SocketCAN keeps them in the top bits of can_id; here they are separate so
  // that `id` is always the bare identifier).
  static constexpr std::uint8_t kFlagExtended = 1u << 0;  // 29-bit id (CAN_EFF_FLAG)
  static constexpr std::uint8_t kFlagRtr = 1u << 1;       // remote request (CAN_RTR_FLAG)
  static constexpr std::uint8_t kFlagError = 1u << 2;     // error frame (CAN_ERR_FLAG): `id`
                                                          // holds the error class bits

  std::uint32_t id = 0;                      // identifier, 11 or 29 bits (no flag bits)
  std::uint8_t flags = 0;                    // kFlag* bits
  std::uint8_t dlc = 0;                      // payload length in bytes, 0..8
  std::array<std::uint8_t, kMaxDlc> data{};  // bytes past dlc are zero
  std::int64_t timestamp_ns = 0;  // reception (or transmit request) time, CLOCK_MONOTONIC, ns

  [[nodiscard]] constexpr bool isExtended() const { return (flags & kFlagExtended) != 0; }
  [[nodiscard]] constexpr bool isRtr() const { return (flags & kFlagRtr) != 0; }
  [[nodiscard]] constexpr bool isError() const { return (flags & kFlagError) != 0; }

  // A data frame with a 29-bit id; bytes beyond 8 are ignored (the caller keeps dlc <= 8).
  static constexpr CanFrame extended(std::uint32_t ext_id,
                                     std::initializer_list<std::uint8_t> bytes,
                                     std::int64_t t_ns = 0) {
    CanFrame f;
    f.id = ext_id & kExtIdMask;
    f.flags = kFlagExtended;
    for (const std::uint8_t b : bytes) {
      if (f.dlc == kMaxDlc) break;
      f.data[f.dlc++] = b;
    }
    f.timestamp_ns = t_ns;
    return f;
  }
  // A data frame with an 11-bit id.
  static constexpr CanFrame standard(std::uint32_t std_id,
                                     std::initializer_list<std::uint8_t> bytes,
                                     std::int64_t t_ns = 0) {
    CanFrame f = extended(0, bytes, t_ns);
    f.id = std_id & kStdIdMask;
    f.flags = 0;
    return f;
  }

  // Same frame on the wire: id, flags, dlc and the first dlc bytes (the timestamp is not
  // compared: it says when, not what).
  [[nodiscard]] constexpr bool sameContent(const CanFrame& o) const {
    if (id != o.id || flags != o.flags || dlc != o.dlc) return false;
    for (std::uint8_t i = 0; i < dlc && i < kMaxDlc; ++i) {
      if (data[i] != o.data[i]) return false;
    }
    return true;
  }
};

}  // namespace ssl::hal
