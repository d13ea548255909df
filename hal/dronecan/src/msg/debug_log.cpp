// Serialization of uavcan.protocol.debug.LogMessage.
#include <algorithm>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/byte_array.hpp"
#include "hal/dronecan/msg/log_message.hpp"

namespace ssl::hal::dronecan::msg {

namespace {

template <std::size_t N>
bool copyTruncating(std::string_view s, std::array<char, N>& out, std::size_t& length) {
  length = std::min(s.size(), N);
  std::copy_n(s.begin(), length, out.begin());
  return length == s.size();
}

}  // namespace

bool LogMessage::setSource(std::string_view s) { return copyTruncating(s, source, source_length); }

bool LogMessage::setText(std::string_view t) { return copyTruncating(t, text, text_length); }

std::size_t LogMessage::encode(std::span<std::uint8_t> out) const {
  if (source_length > kMaxSource || text_length > kMaxText) return kEncodeError;
  BitWriter w(out);
  w.writeUnsignedSaturated(static_cast<std::uint8_t>(level), 3);  // LogLevel.value
  detail::writeByteArray<char>(w, {source.data(), source_length},
                               detail::arrayLengthBits(kMaxSource));
  detail::writeByteArray<char>(w, {text.data(), text_length}, 0);  // tail array
  return w.overflow() ? kEncodeError : w.byteLength();
}

bool LogMessage::decode(std::span<const std::uint8_t> payload, LogMessage& out) {
  BitReader r(payload);
  out.level = static_cast<Level>(r.readUnsigned(3));
  if (r.overflow()) return false;
  if (!detail::readByteArray(r, out.source, out.source_length,
                             detail::arrayLengthBits(kMaxSource))) {
    return false;
  }
  return detail::readTailByteArray(r, out.text, out.text_length);
}

}  // namespace ssl::hal::dronecan::msg
