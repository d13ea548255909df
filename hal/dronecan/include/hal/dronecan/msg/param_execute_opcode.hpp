// uavcan.protocol.param.ExecuteOpcode (service 10): save or erase the stored parameters.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/dsdl_signature.hpp"

namespace ssl::hal::dronecan::msg {

// DSDL: uint8 opcode; int48 argument --- int48 argument; bool ok. Request 56 bits (7 bytes),
// response 49 bits (7 bytes, 7 bits of padding).
struct ParamExecuteOpcode {
  static constexpr std::uint8_t kOpcodeSave = 0;
  static constexpr std::uint8_t kOpcodeErase = 1;
  static constexpr std::string_view kNormalizedDefinition =
      "uavcan.protocol.param.ExecuteOpcode\nsaturated uint8 opcode\nsaturated int48 argument\n"
      "---\nsaturated int48 argument\nsaturated bool ok";
  static constexpr ServiceType kType{10, 0x3B131AC5EB69D2CDull, 7, 7,
                                     "uavcan.protocol.param.ExecuteOpcode"};
  static_assert(dsdlSignature(kNormalizedDefinition) == kType.signature);
};

struct ParamExecuteOpcodeRequest {
  std::uint8_t opcode = ParamExecuteOpcode::kOpcodeSave;
  std::int64_t argument = 0;  // int48, saturated on the wire

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeRequest& out);
};

struct ParamExecuteOpcodeResponse {
  std::int64_t argument = 0;  // int48, saturated on the wire
  bool ok = false;

  [[nodiscard]] std::size_t encode(std::span<std::uint8_t> out) const;
  static bool decode(std::span<const std::uint8_t> payload, ParamExecuteOpcodeResponse& out);
};

}  // namespace ssl::hal::dronecan::msg
