// IEEE 754 binary16 <-> float conversion for DSDL float16 fields.
#pragma once

#include <cstdint>

namespace ssl::hal::dronecan {

// float -> half, rounding to nearest with ties away from zero, which is what libuavcan's and
// libcanard's converters do for normal numbers (so our frames match theirs bit for bit);
// subnormal halves are rounded the same way, exactly (libuavcan rounds them twice through
// the FPU). Magnitudes that round above 65504 become infinity, infinities stay infinities,
// NaN becomes 0x7FFF with the input's sign, as libuavcan does. Saturation of finite values
// (the DSDL "saturated" cast) is the serializer's job, not this function's.
std::uint16_t floatToHalf(float value);

// half -> float, exact (every half is a float). NaN stays NaN, infinities stay infinities.
float halfToFloat(std::uint16_t half);

}  // namespace ssl::hal::dronecan
