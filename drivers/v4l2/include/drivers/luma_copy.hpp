// copyPackedLuma: the Y bytes of a packed 4:2:2 frame (YUYV, UYVY) into a luma image.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/image_view.hpp"

namespace ssl::drivers {

// ImageView has a unit element step, so the Y of YUYV (every second byte) cannot be viewed in
// place: it is copied, once per frame, into a buffer sized at start-up (0.2 ms for 640x480 on
// the development machine, see docs/architecture.md). `y_offset` is 0 for YUYV/YVYU, 1 for
// UYVY/VYUY; `src_stride` is the packed row in bytes (bytesperline, >= 2 * dst.width).
void copyPackedLuma(const std::uint8_t* src, std::ptrdiff_t src_stride, int y_offset,
                    ImageView<std::uint8_t> dst);

}  // namespace ssl::drivers
