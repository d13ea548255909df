// uavcan.protocol.debug.LogMessage (16383): a human-readable log line from a node.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: LogLevel level (uint3 value: DEBUG 0, INFO 1, WARNING 2, ERROR 3); uint8[<=31]
// source (5-bit length prefix); uint8[<=90] text (tail-array optimised). Longest: 3 + 5 +
// 248 + 720 bits = 122 bytes.
struct LogMessage {
  enum class Level : std::uint8_t { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };
  static constexpr std::size_t kMaxSource = 31;
  static constexpr std::size_t kMaxText = 90;
  static constexpr std::uint64_t kLevelSignature = 0x711BF141AF572346ull;  // LogLevel
  static_assert(dsdlSignature("uavcan.protocol.debug.LogLevel\nsaturated uint3 value") ==
                kLevelSignature);
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.debug.LogMessage\nuavcan.protocol.debug.LogLevel level\n"
      "saturated uint8[<=31] source\nsaturated uint8[<=90] text";
  static constexpr DataType kType{16383, 0xD654A48E0C049D75ull, 122,
                                  "uavcan.protocol.debug.LogMessage"};
  static_assert(extendSignature(dsdlSignature(kNormalizedDefinition), kLevelSignature) ==
                kType.signature);

  // The wire carries 3 bits: 4..7 are decoded as they are (unnamed levels), 8+ saturate to 7.
  Level level = Level::kDebug;
  std::array<char, kMaxSource> source{};
  std::size_t source_length = 0;
  std::array<char, kMaxText> text{};
  std::size_t text_length = 0;

  [[nodiscard]] std::string_view sourceView() const { return {source.data(), source_length}; }
  [[nodiscard]] std::string_view textView() const { return {text.data(), text_length}; }
  // A log line cut short is still worth sending: these store what fits, and return false if
  // they had to cut, so the caller knows.
  bool setSource(std::string_view s);
  bool setText(std::string_view t);

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, LogMessage& out);
};

}  // namespace ssl::hal::dronecan::msg
