// kCacheLineBytes: the alignment that keeps data written by different threads apart.
#pragma once

#include <cstddef>

namespace ssl::rt {

// 64 bytes: the L1 line of the x86-64 development machines and of the Cortex-A53/A72 class
// AArch64 boards the vehicle runs. A constant rather than
// std::hardware_destructive_interference_size because GCC warns that the latter's value
// depends on -mtune, which would make the layout of these types differ between translation
// units built with different flags.
inline constexpr std::size_t kCacheLineBytes = 64;

}  // namespace ssl::rt
