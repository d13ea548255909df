// Helpers of the DroneCAN message tests: byte vectors from hex text, encoding into a vector.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hal/dronecan/data_type.hpp"

namespace ssl::hal::dronecan::test {

using Bytes = std::vector<std::uint8_t>;

// "0A1bff" -> {0x0A, 0x1B, 0xFF}: the long reference vectors are pasted as hex text.
inline Bytes fromHex(std::string_view hex) {
  auto nibble = [](char c) -> std::uint8_t {
    if (c >= '0' && c <= '9') return static_cast<std::uint8_t>(c - '0');
    if (c >= 'a' && c <= 'f') return static_cast<std::uint8_t>(c - 'a' + 10);
    return static_cast<std::uint8_t>(c - 'A' + 10);
  };
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>((nibble(hex[i]) << 4) | nibble(hex[i + 1])));
  }
  return out;
}

// The encoded bytes, or an empty vector (and a test failure) if encode() refused.
template <typename Msg>
Bytes encoded(const Msg& m) {
  std::array<std::uint8_t, 512> buf{};
  const std::size_t n = m.encode(buf);
  EXPECT_NE(n, kEncodeError);
  if (n == kEncodeError) return {};
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

// encode() into a buffer of exactly `size` bytes (to check the refusal of a short buffer).
template <typename Msg>
std::size_t encodeInto(const Msg& m, std::size_t size) {
  std::array<std::uint8_t, 512> buf{};
  return m.encode(std::span<std::uint8_t>(buf.data(), size));
}

inline Bytes prefix(const Bytes& b, std::size_t n) {
  return Bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
}

}  // namespace ssl::hal::dronecan::test
