// Fuzz target: the V4L2 frame path (checkFrameLayout, then convertFrame) on arbitrary
// negotiated layouts, buffer sizes, flags and contents (GREY/NV12/YU12, YUYV/UYVY, MJPEG).
#include <linux/videodev2.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/image.hpp"
#include "drivers/frame_conversion.hpp"
#include "drivers/mjpeg_decoder.hpp"
#include "drivers/pixel_format.hpp"
#include "fuzz_check.hpp"

namespace {

namespace drv = ssl::drivers;

// The input: an 18-byte header, then the mapped buffer (its size is the buffer's length).
//   [0]      pixel format: index into kFormats (modulo)
//   [1..2]   width - 1, little-endian, modulo 1024;  [3..4] height - 1, the same
//   [5..8]   bytesperline;  [9..12] sizeimage;  [13..16] bytesused (little-endian u32: the
//            driver's figures, any value)
//   [17]     bit 0: V4L2_BUF_FLAG_ERROR
constexpr std::size_t kHeaderBytes = 18;
constexpr std::array<std::uint32_t, 7> kFormats = {
    V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_NV12,  V4L2_PIX_FMT_YUV420, V4L2_PIX_FMT_YUYV,
    V4L2_PIX_FMT_UYVY, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_RGB24};

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
int side(const std::uint8_t* p) { return 1 + (p[0] | p[1] << 8) % 1024; }

}  // namespace

// Properties: whatever the driver reports, a layout that checkFrameLayout accepts never makes
// convertFrame (or the detector reading the frame it returns) touch a byte outside the
// mapped buffer; a good frame has the negotiated size.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kHeaderBytes) return 0;
  static drv::MjpegDecoder jpeg = std::move(drv::MjpegDecoder::create().value());
  const drv::FrameLayout layout{drv::lumaSource(kFormats[data[0] % kFormats.size()]),
                                side(data + 1), side(data + 3), u32(data + 5), u32(data + 9)};
  if (!drv::checkFrameLayout(layout).ok()) return 0;
  const drv::DequeuedBuffer b{(data[17] & 1u) != 0 ? V4L2_BUF_FLAG_ERROR : 0u, u32(data + 13),
                              static_cast<std::uint32_t>(size - kHeaderBytes)};
  ssl::Image<std::uint8_t> scratch(layout.width, layout.height);
  ssl::ImageView<const std::uint8_t> image;
  const drv::FrameVerdict v =
      drv::convertFrame(layout, b, data + kHeaderBytes, scratch.view(), &jpeg, image);
  if (v != drv::FrameVerdict::kGood) return 0;
  FUZZ_CHECK(image.width == layout.width && image.height == layout.height);
  unsigned sum = 0;  // what the detector does: read every pixel
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.row(y);
    for (int x = 0; x < image.width; ++x) sum += row[x];
  }
  volatile unsigned sink = sum;
  (void)sink;
  return 0;
}
