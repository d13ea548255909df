// convertFrame and the layout check that makes its reads stay inside the mapped buffer.
#include "drivers/frame_conversion.hpp"

#include <string>

#include "drivers/luma_copy.hpp"

namespace ssl::drivers {

Status checkFrameLayout(const FrameLayout& layout) {
  if (layout.width <= 0 || layout.height <= 0) {
    return Error{"frame size " + std::to_string(layout.width) + "x" +
                 std::to_string(layout.height) + " is not positive"};
  }
  if (layout.luma == LumaSource::kUnsupported) return Error{"unsupported pixel format"};
  if (layout.luma == LumaSource::kJpeg) return {};  // the decoder checks the size itself
  // In 64 bits: bytesperline x height wraps in 32 (0x40000000 x 516 is 0 mod 2^32), and a
  // wrapped product let any sizeimage pass while the rows reached 2^30 bytes apart.
  const std::uint64_t min_stride =
      static_cast<std::uint64_t>(layout.width) * (layout.luma == LumaSource::kPlanar ? 1 : 2);
  const std::uint64_t rows_bytes =
      std::uint64_t{layout.bytesperline} * static_cast<std::uint64_t>(layout.height);
  if (layout.bytesperline < min_stride || layout.sizeimage < rows_bytes) {
    return Error{"inconsistent format: bytesperline " + std::to_string(layout.bytesperline) +
                 ", sizeimage " + std::to_string(layout.sizeimage)};
  }
  return {};
}

const char* toString(FrameVerdict v) {
  switch (v) {
    case FrameVerdict::kGood:
      return "good";
    case FrameVerdict::kErrorFlag:
      return "V4L2_BUF_FLAG_ERROR";
    case FrameVerdict::kShort:
      return "short buffer";
    case FrameVerdict::kWrongSize:
      return "wrong size";
    case FrameVerdict::kCorrupt:
      return "corrupt JPEG";
    case FrameVerdict::kUnsupported:
      return "unsupported format";
  }
  return "?";
}

FrameVerdict convertFrame(const FrameLayout& layout, const DequeuedBuffer& b,
                          const std::uint8_t* data, ImageView<std::uint8_t> scratch,
                          MjpegDecoder* jpeg, ImageView<const std::uint8_t>& image) {
  switch (checkBuffer(b, layout.sizeimage, layout.luma == LumaSource::kJpeg)) {
    case BufferVerdict::kGood:
      break;
    case BufferVerdict::kErrorFlag:
      return FrameVerdict::kErrorFlag;
    case BufferVerdict::kShort:
      return FrameVerdict::kShort;
    case BufferVerdict::kWrongSize:
      return FrameVerdict::kWrongSize;
  }
  switch (layout.luma) {
    case LumaSource::kPlanar:
      image = {data, layout.width, layout.height, static_cast<std::ptrdiff_t>(layout.bytesperline)};
      return FrameVerdict::kGood;
    case LumaSource::kPackedY0:
    case LumaSource::kPackedY1:
      copyPackedLuma(data, layout.bytesperline, layout.luma == LumaSource::kPackedY1 ? 1 : 0,
                     scratch);
      image = scratch;
      return FrameVerdict::kGood;
    case LumaSource::kJpeg:
      if (jpeg == nullptr) return FrameVerdict::kUnsupported;
      switch (jpeg->decodeLuma(data, b.bytesused, scratch)) {
        case JpegResult::kOk:
          image = scratch;
          return FrameVerdict::kGood;
        case JpegResult::kCorrupt:
          return FrameVerdict::kCorrupt;
        case JpegResult::kWrongSize:
          return FrameVerdict::kWrongSize;
      }
      return FrameVerdict::kCorrupt;
    case LumaSource::kUnsupported:
      break;
  }
  return FrameVerdict::kUnsupported;
}

}  // namespace ssl::drivers
