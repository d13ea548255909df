// DSDL bit packing: byte-sized chunks least significant first, each chunk MSB first.
#include "hal/dronecan/bit_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "hal/dronecan/float16.hpp"

namespace ssl::hal::dronecan {

BitWriter::BitWriter(std::span<std::uint8_t> buffer) : buf_(buffer) {
  std::fill(buf_.begin(), buf_.end(), std::uint8_t{0});
}

void BitWriter::writeChunk(std::uint8_t chunk, unsigned bits) {
  // Left-align the chunk in 16 bits, then shift to the current bit offset: the high byte
  // lands in the current byte, the low byte (if any bits spill) in the next.
  const unsigned offset = bit_ % 8;
  const auto aligned = static_cast<std::uint16_t>(
      static_cast<std::uint16_t>(static_cast<std::uint16_t>(chunk) << (16 - bits)) >> offset);
  const std::size_t byte = bit_ / 8;
  buf_[byte] = static_cast<std::uint8_t>(buf_[byte] | (aligned >> 8));
  if (offset + bits > 8) buf_[byte + 1] = static_cast<std::uint8_t>(buf_[byte + 1] | aligned);
  bit_ += bits;
}

void BitWriter::writeUnsigned(std::uint64_t value, unsigned bits) {
  if (bits == 0) return;
  if (overflow_ || bits > 64 || bit_ + bits > buf_.size() * 8) {
    overflow_ = true;
    return;
  }
  for (unsigned done = 0; done < bits; done += 8) {
    const unsigned n = std::min(8u, bits - done);
    const auto chunk = static_cast<std::uint8_t>((value >> done) & ((1u << n) - 1u));
    writeChunk(chunk, n);
  }
}

void BitWriter::writeSigned(std::int64_t value, unsigned bits) {
  writeUnsigned(static_cast<std::uint64_t>(value), bits);
}

void BitWriter::writeUnsignedSaturated(std::uint64_t value, unsigned bits) {
  const std::uint64_t max = bits >= 64 ? ~0ull : (1ull << bits) - 1;
  writeUnsigned(std::min(value, max), bits);
}

void BitWriter::writeSignedSaturated(std::int64_t value, unsigned bits) {
  const std::int64_t max = bits >= 64 ? INT64_MAX : (std::int64_t{1} << (bits - 1)) - 1;
  const std::int64_t min = bits >= 64 ? INT64_MIN : -(std::int64_t{1} << (bits - 1));
  writeSigned(std::clamp(value, min, max), bits);
}

void BitWriter::writeFloat16(float value) {
  constexpr float kMaxHalf = 65504.0f;
  if (std::isfinite(value)) value = std::clamp(value, -kMaxHalf, kMaxHalf);
  writeUnsigned(floatToHalf(value), 16);
}

void BitWriter::writeFloat32(float value) {
  writeUnsigned(std::bit_cast<std::uint32_t>(value), 32);
}

void BitWriter::writeVoid(unsigned bits) {
  while (bits > 0 && !overflow_) {
    const unsigned n = std::min(bits, 64u);
    writeUnsigned(0, n);
    bits -= n;
  }
}

std::uint8_t BitReader::readChunk(unsigned bits) {
  const unsigned offset = bit_ % 8;
  const std::size_t byte = bit_ / 8;
  auto window = static_cast<std::uint16_t>(buf_[byte] << 8);
  if (offset + bits > 8) window = static_cast<std::uint16_t>(window | buf_[byte + 1]);
  bit_ += bits;
  return static_cast<std::uint8_t>(
      static_cast<std::uint16_t>(static_cast<std::uint16_t>(window << offset) >> (16 - bits)));
}

std::uint64_t BitReader::readUnsigned(unsigned bits) {
  if (bits == 0) return 0;
  if (overflow_ || bits > 64 || bit_ + bits > buf_.size() * 8) {
    overflow_ = true;
    return 0;
  }
  std::uint64_t value = 0;
  for (unsigned done = 0; done < bits; done += 8) {
    const unsigned n = std::min(8u, bits - done);
    value |= static_cast<std::uint64_t>(readChunk(n)) << done;
  }
  return value;
}

std::int64_t BitReader::readSigned(unsigned bits) {
  const std::uint64_t raw = readUnsigned(bits);
  if (bits == 0 || bits >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign_bit = 1ull << (bits - 1);
  return static_cast<std::int64_t>((raw ^ sign_bit) - sign_bit);  // sign extension
}

float BitReader::readFloat16() { return halfToFloat(static_cast<std::uint16_t>(readUnsigned(16))); }

float BitReader::readFloat32() {
  return std::bit_cast<float>(static_cast<std::uint32_t>(readUnsigned(32)));
}

void BitReader::skip(unsigned bits) {
  if (overflow_ || bit_ + bits > buf_.size() * 8) {
    overflow_ = true;
    return;
  }
  bit_ += bits;
}

}  // namespace ssl::hal::dronecan
