// BitWriter / BitReader: DSDL (UAVCAN v0) bit-level serialization over fixed buffers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ssl::hal::dronecan {

// Specification 3 "Byte order and bit order": fields are packed with no alignment, bits
// filled from the most significant bit of each byte; a multi-byte value is cut into its
// bytes least significant first, and the last, partial byte contributes only its low bits.
// E.g. the 12-bit value 0xEDA is the bit sequence 11011010 1110 (0xDA, then 0xE).
// Errors are sticky flags, checked once at the end: writing past the buffer or reading past
// the payload sets overflow() and the value is dropped (writes) or read as 0 (reads).

class BitWriter {
 public:
  // Zero-fills `buffer`: padding and void fields are zero bits.
  explicit BitWriter(std::span<std::uint8_t> buffer);

  void writeUnsigned(std::uint64_t value, unsigned bits);  // bits 0..64 (0: no-op); truncated
  void writeSigned(std::int64_t value, unsigned bits);     // two's complement, truncated
  // DSDL "saturated" cast: out-of-range values are clamped to the field's range.
  void writeUnsignedSaturated(std::uint64_t value, unsigned bits);
  void writeSignedSaturated(std::int64_t value, unsigned bits);
  void writeBool(bool value) { writeUnsigned(value ? 1u : 0u, 1); }
  // Saturated float16: finite values clamped to +-65504, inf and NaN kept.
  void writeFloat16(float value);
  void writeFloat32(float value);
  void writeVoid(unsigned bits);

  [[nodiscard]] std::size_t bitLength() const { return bit_; }
  [[nodiscard]] std::size_t byteLength() const { return (bit_ + 7) / 8; }
  [[nodiscard]] bool overflow() const { return overflow_; }

 private:
  void writeChunk(std::uint8_t chunk, unsigned bits);  // bits 1..8, MSB first

  std::span<std::uint8_t> buf_;
  std::size_t bit_ = 0;
  bool overflow_ = false;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> payload) : buf_(payload) {}

  std::uint64_t readUnsigned(unsigned bits);
  std::int64_t readSigned(unsigned bits);  // sign-extended
  bool readBool() { return readUnsigned(1) != 0; }
  float readFloat16();
  float readFloat32();
  void skip(unsigned bits);

  [[nodiscard]] std::size_t bitPosition() const { return bit_; }
  [[nodiscard]] std::size_t bitsLeft() const {
    return bit_ >= buf_.size() * 8 ? 0 : buf_.size() * 8 - bit_;
  }
  [[nodiscard]] bool overflow() const { return overflow_; }

 private:
  std::uint8_t readChunk(unsigned bits);

  std::span<const std::uint8_t> buf_;
  std::size_t bit_ = 0;
  bool overflow_ = false;
};

}  // namespace ssl::hal::dronecan
