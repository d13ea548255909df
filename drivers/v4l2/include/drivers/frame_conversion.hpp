// convertFrame: a dequeued V4L2 buffer to the luma image the detector sees, without a device.
#pragma once

#include <cstdint>

#include "base/image_view.hpp"
#include "base/result.hpp"
#include "drivers/buffer_check.hpp"
#include "drivers/mjpeg_decoder.hpp"
#include "drivers/pixel_format.hpp"

namespace ssl::drivers {

// The buffer layout negotiated with the camera (VIDIOC_S_FMT's answer at the configured size).
struct FrameLayout {
  LumaSource luma = LumaSource::kUnsupported;
  int width = 0;  // pixels
  int height = 0;
  std::uint32_t bytesperline = 0;  // row stride of the luma plane or packed row (raw formats)
  std::uint32_t sizeimage = 0;     // bytes of a whole raw frame (the driver's own figure)
};

// Whether the layout is one convertFrame can read safely: positive size, a supported luma
// source, and for raw formats a row stride of at least width (planar) or 2 x width (packed)
// and a frame size holding `height` rows of that stride. The driver's answer is checked
// here, once, so that convertFrame only has to compare each buffer with sizeimage. The
// error says which figures are inconsistent ("inconsistent format: bytesperline 1280,
// sizeimage 1000").
[[nodiscard]] Status checkFrameLayout(const FrameLayout& layout);

enum class FrameVerdict : std::uint8_t {
  kGood,
  kErrorFlag,    // V4L2_BUF_FLAG_ERROR
  kShort,        // fewer bytes than a frame (checkBuffer)
  kWrongSize,    // more bytes than the buffer, or a JPEG of another size
  kCorrupt,      // a JPEG libjpeg-turbo could not decode without warnings
  kUnsupported,  // the layout's luma source is kUnsupported (a set-up bug)
};

[[nodiscard]] const char* toString(FrameVerdict v);

// The luma of one dequeued buffer: `data` is the mapped buffer (b.length bytes), `layout`
// passed checkFrameLayout. Planar formats are returned as a view into `data` (no copy);
// packed 4:2:2 formats are copied into `scratch` and JPEG decoded into it (`scratch` is
// width x height, sized at start-up; `jpeg` must be non-null for kJpeg). On kGood, `image`
// is the frame; otherwise it is left untouched. No allocation.
FrameVerdict convertFrame(const FrameLayout& layout, const DequeuedBuffer& b,
                          const std::uint8_t* data, ImageView<std::uint8_t> scratch,
                          MjpegDecoder* jpeg, ImageView<const std::uint8_t>& image);

}  // namespace ssl::drivers
