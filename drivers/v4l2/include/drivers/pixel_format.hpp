// Pixel formats the camera driver accepts (V4L2 fourcc codes) and where their luma is.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ssl::drivers {

// How the 8-bit luma plane is obtained from a buffer of that format.
enum class LumaSource : std::uint8_t {
  kPlanar,    // the buffer starts with a W x H luma plane (row stride bytesperline):
              // handed out without a copy (GREY, NV12, NV21, NV16, NV61, YU12, YV12, 422P)
  kPackedY0,  // 4:2:2 packed, Y at even bytes (YUYV, YVYU): luma copied out
  kPackedY1,  // 4:2:2 packed, Y at odd bytes (UYVY, VYUY): luma copied out
  kJpeg,      // MJPG / JPEG: decoded (libjpeg-turbo) straight to grey
  kUnsupported,
};

[[nodiscard]] LumaSource lumaSource(std::uint32_t fourcc);

// "YUYV"; non-printable bytes as '?'. A big-endian flag (bit 31) is shown as "-BE".
[[nodiscard]] std::string fourccText(std::uint32_t fourcc);

// The fourcc of a 4-character name ("GREY", "YUYV", "MJPG"); nullopt if not 4 characters.
[[nodiscard]] std::optional<std::uint32_t> parseFourcc(std::string_view text);

}  // namespace ssl::drivers
