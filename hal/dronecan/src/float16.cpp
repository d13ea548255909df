// float16 conversion by integer arithmetic on the IEEE bit patterns (no FPU rounding modes).
#include "hal/dronecan/float16.hpp"

#include <bit>

namespace ssl::hal::dronecan {

std::uint16_t floatToHalf(float value) {
  const auto bits = std::bit_cast<std::uint32_t>(value);
  const auto sign = static_cast<std::uint16_t>((bits >> 16) & 0x8000u);
  const std::uint32_t magnitude = bits & 0x7FFFFFFFu;
  if (magnitude >= 0x7F800000u) {  // infinity or NaN: all exponent bits set
    return static_cast<std::uint16_t>(sign | (magnitude > 0x7F800000u ? 0x7FFFu : 0x7C00u));
  }
  const int exponent = static_cast<int>(magnitude >> 23) - 127;  // unbiased
  std::uint32_t mantissa = (magnitude & 0x7FFFFFu) | 0x800000u;  // 24 bits with the hidden 1
  if (exponent < -25) return sign;  // below half the smallest subnormal (2^-25): zero
  if (exponent >= -14) {
    // Normal half: keep 11 of the 24 mantissa bits; drop 13 with round-half-away.
    std::uint32_t rounded = (mantissa + 0x1000u) >> 13;  // 11 or 12 bits
    int e = exponent;
    if (rounded == 0x800u) {  // mantissa overflowed into the next binade
      rounded >>= 1;
      ++e;
    }
    if (e > 15) return static_cast<std::uint16_t>(sign | 0x7C00u);  // rounds above 65504
    return static_cast<std::uint16_t>(sign | (static_cast<std::uint32_t>(e + 15) << 10) |
                                      (rounded & 0x3FFu));
  }
  // Subnormal half: value = m * 2^-24 with m in [0, 1023]; value = mantissa * 2^(exponent-23),
  // so m = mantissa >> (-14 - exponent + 13) with round-half-away. A carry into 1024 is the
  // smallest normal, which the bit pattern already encodes (exponent field 1, mantissa 0).
  const int shift = -exponent - 1;  // 14..24
  mantissa += 1u << (shift - 1);
  return static_cast<std::uint16_t>(sign | (mantissa >> shift));
}

float halfToFloat(std::uint16_t half) {
  const std::uint32_t sign = static_cast<std::uint32_t>(half & 0x8000u) << 16;
  const std::uint32_t exponent = (half >> 10) & 0x1Fu;
  std::uint32_t mantissa = half & 0x3FFu;
  std::uint32_t bits = 0;
  if (exponent == 0x1Fu) {
    bits = sign | 0x7F800000u | (mantissa << 13);  // infinity, or NaN with its payload
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112u) << 23) | (mantissa << 13);  // rebias 15 -> 127
  } else if (mantissa == 0) {
    bits = sign;  // signed zero
  } else {
    // Subnormal half: normalise. value = mantissa * 2^-24.
    int e = -14;
    while ((mantissa & 0x400u) == 0) {
      mantissa <<= 1;
      --e;
    }
    bits = sign | (static_cast<std::uint32_t>(e + 127) << 23) | ((mantissa & 0x3FFu) << 13);
  }
  return std::bit_cast<float>(bits);
}

}  // namespace ssl::hal::dronecan
