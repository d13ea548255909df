// lumaSource / fourccText / parseFourcc.
#include "drivers/pixel_format.hpp"

#include <linux/videodev2.h>

namespace ssl::drivers {

LumaSource lumaSource(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_GREY:
    case V4L2_PIX_FMT_NV12:
    case V4L2_PIX_FMT_NV21:
    case V4L2_PIX_FMT_NV16:
    case V4L2_PIX_FMT_NV61:
    case V4L2_PIX_FMT_YUV420:
    case V4L2_PIX_FMT_YVU420:
    case V4L2_PIX_FMT_YUV422P:
      return LumaSource::kPlanar;
    case V4L2_PIX_FMT_YUYV:
    case V4L2_PIX_FMT_YVYU:
      return LumaSource::kPackedY0;
    case V4L2_PIX_FMT_UYVY:
    case V4L2_PIX_FMT_VYUY:
      return LumaSource::kPackedY1;
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG:
      return LumaSource::kJpeg;
    default:
      return LumaSource::kUnsupported;
  }
}

std::string fourccText(std::uint32_t fourcc) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((fourcc >> (8 * i)) & 0x7F);
    s += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  if ((fourcc & (1u << 31)) != 0) s += "-BE";
  return s;
}

std::optional<std::uint32_t> parseFourcc(std::string_view text) {
  if (text.size() != 4) return std::nullopt;
  return v4l2_fourcc(text[0], text[1], text[2], text[3]);
}

}  // namespace ssl::drivers
