// imageDigest: a cheap fingerprint of an image's pixels, to tell a repeated frame from a new one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "base/image_view.hpp"

namespace ssl {

// A 64-bit digest of every `row_step`-th row of `image` (all of each row's pixels, its size
// mixed in). A camera's images differ from frame to frame by their sensor noise alone, so two
// consecutive frames with the same digest are the same image handed out twice: a frozen
// driver or pipeline (a frozen frame must not pass for a view of a scene that stands still).
// Not a cryptographic hash; collisions between different images are ~2^-64. Rows are read
// 8 bytes at a time (memcpy: no alignment assumed); about 10 us for 640x480 with row_step 4.
inline std::uint64_t imageDigest(ImageView<const std::uint8_t> image, int row_step = 4) {
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ULL;  // 2^64 / golden ratio (Fibonacci hash)
  std::uint64_t h =
      static_cast<std::uint64_t>(image.width) * kMul ^ static_cast<std::uint64_t>(image.height);
  const auto mix = [&h](std::uint64_t v) {
    h ^= v + kMul + (h << 6) + (h >> 2);
    h *= kMul;
  };
  if (row_step < 1) row_step = 1;
  for (int y = 0; y < image.height; y += row_step) {
    const std::uint8_t* p = image.row(y);
    int x = 0;
    for (; x + 8 <= image.width; x += 8) {
      std::uint64_t v = 0;
      std::memcpy(&v, p + x, sizeof v);
      mix(v);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + x, static_cast<std::size_t>(image.width - x));
    mix(tail ^ static_cast<std::uint64_t>(y));
  }
  return h;
}

}  // namespace ssl
