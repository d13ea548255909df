// copyPackedLuma: a stride-2 gather, written so the compiler vectorises it.
#include "drivers/luma_copy.hpp"

namespace ssl::drivers {

void copyPackedLuma(const std::uint8_t* src, std::ptrdiff_t src_stride, int y_offset,
                    ImageView<std::uint8_t> dst) {
  for (int y = 0; y < dst.height; ++y) {
    const std::uint8_t* s = src + y * src_stride + y_offset;
    std::uint8_t* d = dst.row(y);
    for (int x = 0; x < dst.width; ++x) d[x] = s[2 * static_cast<std::ptrdiff_t>(x)];
  }
}

}  // namespace ssl::drivers
