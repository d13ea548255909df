// uavcan.protocol.param.GetSet (service 11): read or write a parameter by index or name.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"
#include "hal/dronecan/msg/param_value.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: uint13 index; Value value; uint8[<=92] name --- void5; Value value; void5;
// Value default_value; void6; NumericValue max_value; void6; NumericValue min_value;
// uint8[<=92] name. The names are the tail arrays (the rest of the payload); the voids align
// each union to a byte. Request: the name if non-empty, else the index, selects the
// parameter; a non-empty value sets it. Longest: 13 + 1035 + 736 bits = 223 bytes (request),
// 5 + 1035 + 5 + 1035 + 6 + 66 + 6 + 66 + 736 bits = 370 bytes (response).
struct ParamGetSet {
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.param.GetSet\nsaturated uint13 index\n"
      "uavcan.protocol.param.Value value\nsaturated uint8[<=92] name\n---\nvoid5\n"
      "uavcan.protocol.param.Value value\nvoid5\nuavcan.protocol.param.Value default_value\n"
      "void6\nuavcan.protocol.param.NumericValue max_value\nvoid6\n"
      "uavcan.protocol.param.NumericValue min_value\nsaturated uint8[<=92] name";
  static constexpr ServiceType kType{11, 0xA7B622F939D1A4D5ull, 223, 370,
                                     "uavcan.protocol.param.GetSet"};
  // One extension per nested field, request then response fields, in order: value, then
  // value, default_value, max_value, min_value.
  static_assert(
      extendSignature(
          extendSignature(
              extendSignature(extendSignature(extendSignature(dsdlSignature(kNormalizedDefinition),
                                                              ParamValue::kSignature),
                                              ParamValue::kSignature),
                              ParamValue::kSignature),
              ParamNumericValue::kSignature),
          ParamNumericValue::kSignature) == kType.signature);
};

struct ParamGetSetRequest {
  static constexpr std::size_t kMaxName = 92;

  std::uint16_t index = 0;  // 0..8191 (saturated on the wire)
  ParamValue value;         // kEmpty: a read
  std::array<char, kMaxName> name{};
  std::size_t name_length = 0;

  [[nodiscard]] std::string_view nameView() const { return {name.data(), name_length}; }
  bool setName(std::string_view n);  // false (and unchanged) if longer than 92

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, ParamGetSetRequest& out);
};

struct ParamGetSetResponse {
  static constexpr std::size_t kMaxName = 92;

  ParamValue value;  // kEmpty with an empty name: no such parameter
  ParamValue default_value;
  ParamNumericValue max_value;
  ParamNumericValue min_value;
  std::array<char, kMaxName> name{};
  std::size_t name_length = 0;

  [[nodiscard]] std::string_view nameView() const { return {name.data(), name_length}; }
  bool setName(std::string_view n);  // false (and unchanged) if longer than 92

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, ParamGetSetResponse& out);
};

}  // namespace ssl::hal::dronecan::msg
