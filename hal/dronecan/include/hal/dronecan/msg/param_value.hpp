// uavcan.protocol.param.Value, NumericValue and Empty: the unions GetSet carries.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// uavcan.protocol.param.Empty: no fields; the "no value" arm of the unions.
struct ParamEmpty {
  static constexpr std::uint64_t kSignature = 0x6C4D0E8EF37361DFull;
  static_assert(dsdlSignature("uavcan.protocol.param.Empty") == kSignature);
};

// DSDL @union: Empty empty; int64 integer_value; float32 real_value; uint8 boolean_value;
// uint8[<=128] string_value. Tag ceil(log2(5)) = 3 bits, then the selected field only. Only
// ever nested (in GetSet), so the string keeps its 8-bit length prefix.
struct ParamValue {
  enum class Tag : std::uint8_t { kEmpty = 0, kInteger = 1, kReal = 2, kBoolean = 3, kString = 4 };
  static constexpr unsigned kTagBits = 3;
  static constexpr std::size_t kMaxString = 128;
  static constexpr unsigned kMaxBits = kTagBits + 8 + 8 * kMaxString;  // 1035: the string
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.param.Value\n@union\nuavcan.protocol.param.Empty empty\n"
      "saturated int64 integer_value\nsaturated float32 real_value\n"
      "saturated uint8 boolean_value\nsaturated uint8[<=128] string_value";
  static constexpr std::uint64_t kSignature = 0x29F14BF484727267ull;
  static_assert(extendSignature(dsdlSignature(kNormalizedDefinition), ParamEmpty::kSignature) ==
                kSignature);

  // `tag` says which field is the value (declared after the wide fields: no padding).
  std::int64_t integer_value = 0;
  float real_value = 0.0f;
  Tag tag = Tag::kEmpty;
  std::uint8_t boolean_value = 0;  // 0 false, else true
  std::array<char, kMaxString> string_value{};
  std::size_t string_length = 0;

  static ParamValue ofInteger(std::int64_t v);
  static ParamValue ofReal(float v);
  static ParamValue ofBoolean(bool v);
  [[nodiscard]] std::string_view stringView() const { return {string_value.data(), string_length}; }
  bool setString(std::string_view s);  // tag kString; false (and unchanged) beyond 128

  bool write(BitWriter& w) const;                   // false: tag or string length out of range
  static bool read(BitReader& r, ParamValue& out);  // false: bad tag, length > 128, short
};

// DSDL @union: Empty empty; int64 integer_value; float32 real_value. Tag 2 bits (3 is
// invalid).
struct ParamNumericValue {
  enum class Tag : std::uint8_t { kEmpty = 0, kInteger = 1, kReal = 2 };
  static constexpr unsigned kTagBits = 2;
  static constexpr unsigned kMaxBits = kTagBits + 64;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.param.NumericValue\n@union\nuavcan.protocol.param.Empty empty\n"
      "saturated int64 integer_value\nsaturated float32 real_value";
  static constexpr std::uint64_t kSignature = 0x0DA6D6FEA22E3587ull;
  static_assert(extendSignature(dsdlSignature(kNormalizedDefinition), ParamEmpty::kSignature) ==
                kSignature);

  std::int64_t integer_value = 0;
  float real_value = 0.0f;
  Tag tag = Tag::kEmpty;

  static ParamNumericValue ofInteger(std::int64_t v);
  static ParamNumericValue ofReal(float v);

  bool write(BitWriter& w) const;                          // false: tag out of range
  static bool read(BitReader& r, ParamNumericValue& out);  // false: tag 3, short payload
};

}  // namespace ssl::hal::dronecan::msg
