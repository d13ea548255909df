// DSDL data type signatures (CRC-64-WE of the normalized definition), computed at compile time.
#pragma once

#include <cstdint>
#include <string_view>

namespace ssl::hal::dronecan {

// Specification 3 "Signature hash function": CRC-64-WE, poly 0x42F0E1EBA9EA3693, init and
// output XOR all ones, not reflected (check value of "123456789": 0x62EC59E3F1A4F00A).
// Our message headers carry their normalized definition and static_assert that it hashes to
// the signature the ecosystem uses, so a typo in a field list fails the build.
class SignatureHash {
 public:
  constexpr SignatureHash() = default;
  // Continues from a finished signature (the spec's "extend" operation).
  static constexpr SignatureHash extending(std::uint64_t signature) {
    SignatureHash h;
    h.crc_ = signature ^ kMask;
    return h;
  }
  constexpr void add(std::uint8_t byte) {
    crc_ ^= static_cast<std::uint64_t>(byte) << 56;
    for (int bit = 0; bit < 8; ++bit) {
      crc_ = (crc_ & (1ull << 63)) != 0 ? (crc_ << 1) ^ kPoly : crc_ << 1;
    }
  }
  constexpr void add(std::string_view text) {
    for (const char c : text) add(static_cast<std::uint8_t>(c));
  }
  constexpr void addLittleEndian(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  [[nodiscard]] constexpr std::uint64_t value() const { return crc_ ^ kMask; }

 private:
  static constexpr std::uint64_t kMask = ~0ull;
  static constexpr std::uint64_t kPoly = 0x42F0E1EBA9EA3693ull;
  std::uint64_t crc_ = kMask;
};

// The DSDL signature of a normalized definition (full name on the first line, '\n' between
// lines, comments and constants removed, cast modes explicit).
constexpr std::uint64_t dsdlSignature(std::string_view normalized_definition) {
  SignatureHash h;
  h.add(normalized_definition);
  return h.value();
}

// Data type signature of a type with one nested type: the DSDL signature extended with the
// nested type's signature, then with itself (spec: "hash extension algorithm").
constexpr std::uint64_t extendSignature(std::uint64_t current, std::uint64_t nested) {
  SignatureHash h = SignatureHash::extending(current);
  h.addLittleEndian(nested);
  h.addLittleEndian(current);
  return h.value();
}

}  // namespace ssl::hal::dronecan
