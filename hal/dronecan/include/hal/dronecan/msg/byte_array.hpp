// DSDL uint8 arrays (strings, ids): length-prefixed when nested, tail-array optimised when the
// last field of the top-level type. The message codecs' shared helpers (namespace detail).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/dronecan/bit_stream.hpp"

namespace ssl::hal::dronecan::msg::detail {

// Spec 3 "Dynamic arrays": the length prefix is ceil(log2(capacity + 1)) bits wide.
constexpr unsigned arrayLengthBits(std::size_t capacity) {
  return static_cast<unsigned>(std::bit_width(capacity));
}
static_assert(arrayLengthBits(255) == 8 && arrayLengthBits(128) == 8 && arrayLengthBits(80) == 7);
static_assert(arrayLengthBits(31) == 5 && arrayLengthBits(16) == 5 && arrayLengthBits(92) == 7);

// `length_bits` 0: the tail array, no prefix (the receiver takes the rest of the payload).
template <typename T>
void writeByteArray(BitWriter& w, std::span<const T> items, unsigned length_bits) {
  if (length_bits > 0) w.writeUnsigned(items.size(), length_bits);
  for (const T c : items) w.writeUnsigned(static_cast<std::uint8_t>(c), 8);
}

// False on a length beyond the capacity (the prefix can encode more) or a short payload;
// `length` is then 0, so a failed decode never leaves an out-of-range length behind.
template <typename T, std::size_t N>
bool readByteArray(BitReader& r, std::array<T, N>& out, std::size_t& length, unsigned length_bits) {
  const auto n = static_cast<std::size_t>(r.readUnsigned(length_bits));
  length = 0;
  if (r.overflow() || n > N) return false;
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(r.readUnsigned(8));
  if (r.overflow()) return false;
  length = n;
  return true;
}

// The tail array: every whole byte left; fewer than 8 bits left over are the padding.
template <typename T, std::size_t N>
bool readTailByteArray(BitReader& r, std::array<T, N>& out, std::size_t& length) {
  const std::size_t n = r.bitsLeft() / 8;
  length = 0;
  if (r.overflow() || n > N) return false;
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(r.readUnsigned(8));
  if (r.overflow()) return false;
  length = n;
  return true;
}

}  // namespace ssl::hal::dronecan::msg::detail
