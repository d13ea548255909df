// Serialization of uavcan.protocol.param: Value, NumericValue, GetSet and ExecuteOpcode.
#include <algorithm>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/byte_array.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/param_value.hpp"

namespace ssl::hal::dronecan::msg {

namespace {

template <std::size_t N>
bool copyName(std::string_view n, std::array<char, N>& name, std::size_t& length) {
  if (n.size() > N) return false;
  std::copy(n.begin(), n.end(), name.begin());
  length = n.size();
  return true;
}

}  // namespace

ParamValue ParamValue::ofInteger(std::int64_t v) {
  ParamValue p;
  p.tag = Tag::kInteger;
  p.integer_value = v;
  return p;
}

ParamValue ParamValue::ofReal(float v) {
  ParamValue p;
  p.tag = Tag::kReal;
  p.real_value = v;
  return p;
}

ParamValue ParamValue::ofBoolean(bool v) {
  ParamValue p;
  p.tag = Tag::kBoolean;
  p.boolean_value = v ? 1 : 0;
  return p;
}

bool ParamValue::setString(std::string_view s) {
  if (!copyName(s, string_value, string_length)) return false;
  tag = Tag::kString;
  return true;
}

bool ParamValue::write(BitWriter& w) const {
  switch (tag) {
    case Tag::kEmpty:
      w.writeUnsigned(0, kTagBits);
      return true;
    case Tag::kInteger:
      w.writeUnsigned(1, kTagBits);
      w.writeSigned(integer_value, 64);
      return true;
    case Tag::kReal:
      w.writeUnsigned(2, kTagBits);
      w.writeFloat32(real_value);
      return true;
    case Tag::kBoolean:
      w.writeUnsigned(3, kTagBits);
      w.writeUnsigned(boolean_value, 8);
      return true;
    case Tag::kString:
      if (string_length > kMaxString) return false;
      w.writeUnsigned(4, kTagBits);
      // Nested: the string keeps its prefix even when the Value is the last field.
      detail::writeByteArray<char>(w, {string_value.data(), string_length},
                                   detail::arrayLengthBits(kMaxString));
      return true;
  }
  return false;  // a tag beyond the union's fields
}

bool ParamValue::read(BitReader& r, ParamValue& out) {
  out = ParamValue{};
  const std::uint64_t tag = r.readUnsigned(kTagBits);
  if (r.overflow()) return false;
  switch (tag) {
    case 0:
      out.tag = Tag::kEmpty;
      return true;
    case 1:
      out.tag = Tag::kInteger;
      out.integer_value = r.readSigned(64);
      return !r.overflow();
    case 2:
      out.tag = Tag::kReal;
      out.real_value = r.readFloat32();
      return !r.overflow();
    case 3:
      out.tag = Tag::kBoolean;
      out.boolean_value = static_cast<std::uint8_t>(r.readUnsigned(8));
      return !r.overflow();
    case 4:
      out.tag = Tag::kString;
      return detail::readByteArray(r, out.string_value, out.string_length,
                                   detail::arrayLengthBits(kMaxString));
    default:
      return false;  // tags 5..7 name no field
  }
}

ParamNumericValue ParamNumericValue::ofInteger(std::int64_t v) {
  ParamNumericValue p;
  p.tag = Tag::kInteger;
  p.integer_value = v;
  return p;
}

ParamNumericValue ParamNumericValue::ofReal(float v) {
  ParamNumericValue p;
  p.tag = Tag::kReal;
  p.real_value = v;
  return p;
}

bool ParamNumericValue::write(BitWriter& w) const {
  switch (tag) {
    case Tag::kEmpty:
      w.writeUnsigned(0, kTagBits);
      return true;
    case Tag::kInteger:
      w.writeUnsigned(1, kTagBits);
      w.writeSigned(integer_value, 64);
      return true;
    case Tag::kReal:
      w.writeUnsigned(2, kTagBits);
      w.writeFloat32(real_value);
      return true;
  }
  return false;
}

bool ParamNumericValue::read(BitReader& r, ParamNumericValue& out) {
  out = ParamNumericValue{};
  const std::uint64_t tag = r.readUnsigned(kTagBits);
  if (r.overflow()) return false;
  switch (tag) {
    case 0:
      out.tag = Tag::kEmpty;
      return true;
    case 1:
      out.tag = Tag::kInteger;
      out.integer_value = r.readSigned(64);
      return !r.overflow();
    case 2:
      out.tag = Tag::kReal;
      out.real_value = r.readFloat32();
      return !r.overflow();
    default:
      return false;  // tag 3 names no field
  }
}

bool ParamGetSetRequest::setName(std::string_view n) { return copyName(n, name, name_length); }

std::size_t ParamGetSetRequest::encode(std::span<std::uint8_t> out) const {
  if (name_length > kMaxName) return kEncodeError;
  BitWriter w(out);
  w.writeUnsignedSaturated(index, 13);
  if (!value.write(w)) return kEncodeError;
  detail::writeByteArray<char>(w, {name.data(), name_length}, 0);  // tail array
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool ParamGetSetRequest::decode(std::span<const std::uint8_t> payload, ParamGetSetRequest& out) {
  BitReader r(payload);
  out.index = static_cast<std::uint16_t>(r.readUnsigned(13));
  if (r.overflow() || !ParamValue::read(r, out.value)) return false;
  return detail::readTailByteArray(r, out.name, out.name_length);
}

bool ParamGetSetResponse::setName(std::string_view n) { return copyName(n, name, name_length); }

std::size_t ParamGetSetResponse::encode(std::span<std::uint8_t> out) const {
  if (name_length > kMaxName) return kEncodeError;
  BitWriter w(out);
  w.writeVoid(5);
  if (!value.write(w)) return kEncodeError;
  w.writeVoid(5);
  if (!default_value.write(w)) return kEncodeError;
  w.writeVoid(6);
  if (!max_value.write(w)) return kEncodeError;
  w.writeVoid(6);
  if (!min_value.write(w)) return kEncodeError;
  detail::writeByteArray<char>(w, {name.data(), name_length}, 0);  // tail array
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool ParamGetSetResponse::decode(std::span<const std::uint8_t> payload, ParamGetSetResponse& out) {
  BitReader r(payload);
  r.skip(5);  // void bits are ignored on reception
  if (r.overflow() || !ParamValue::read(r, out.value)) return false;
  r.skip(5);
  if (r.overflow() || !ParamValue::read(r, out.default_value)) return false;
  r.skip(6);
  if (r.overflow() || !ParamNumericValue::read(r, out.max_value)) return false;
  r.skip(6);
  if (r.overflow() || !ParamNumericValue::read(r, out.min_value)) return false;
  return detail::readTailByteArray(r, out.name, out.name_length);
}

std::size_t ParamExecuteOpcodeRequest::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeUnsigned(opcode, 8);
  w.writeSignedSaturated(argument, 48);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool ParamExecuteOpcodeRequest::decode(std::span<const std::uint8_t> payload,
                                       ParamExecuteOpcodeRequest& out) {
  if (payload.size() != ParamExecuteOpcode::kType.max_request_bytes) return false;
  BitReader r(payload);
  out.opcode = static_cast<std::uint8_t>(r.readUnsigned(8));
  out.argument = r.readSigned(48);
  return !r.overflow();
}

std::size_t ParamExecuteOpcodeResponse::encode(std::span<std::uint8_t> out) const {
  BitWriter w(out);
  w.writeSignedSaturated(argument, 48);
  w.writeBool(ok);
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool ParamExecuteOpcodeResponse::decode(std::span<const std::uint8_t> payload,
                                        ParamExecuteOpcodeResponse& out) {
  if (payload.size() != ParamExecuteOpcode::kType.max_response_bytes) return false;
  BitReader r(payload);
  out.argument = r.readSigned(48);
  out.ok = r.readBool();
  return !r.overflow();
}

}  // namespace ssl::hal::dronecan::msg
