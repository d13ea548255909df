// PaddedFrame: float conversion of a frame into a margin-padded buffer.
#include "ssl/padded_frame.hpp"

#include <string>

namespace ssl {

PaddedFrame::PaddedFrame(int max_width, int max_height)
    : max_width_(max_width), max_height_(max_height) {
  storage_.reset(max_width + 2 * kMargin + kRightSlack, max_height + 2 * kMargin, 0.0F);
  origin_ = storage_.data() + kMargin * storage_.stride() + kMargin;
  // Keep the first image column 64-byte aligned: shift the origin to the next line start.
  // (kMargin = 48 floats = 192 bytes is already a multiple of 64.)
  static_assert((kMargin * sizeof(float)) % 64 == 0, "margin keeps rows aligned");
}

Status PaddedFrame::prepare(int width, int height) {
  if (width <= 0 || height <= 0 || width > max_width_ || height > max_height_) {
    return Error{"frame " + std::to_string(width) + "x" + std::to_string(height) +
                 " does not fit the detector workspace (" + std::to_string(max_width_) + "x" +
                 std::to_string(max_height_) + ")"};
  }
  view_ = ImageView<const float>{origin_, width, height, storage_.stride()};
  return {};
}

Status PaddedFrame::load(ImageView<const std::uint8_t> frame, const Rect& region) {
  if (Status s = prepare(frame.width, frame.height); !s) return s;
  const Rect r = region.clippedTo(Rect{0, 0, frame.width, frame.height});
  for (int y = r.y; y < r.bottom(); ++y) {
    const std::uint8_t* src = frame.row(y) + r.x;
    float* dst = origin_ + y * storage_.stride() + r.x;
    for (int x = 0; x < r.width; ++x) dst[x] = static_cast<float>(src[x]);
  }
  return {};
}

Status PaddedFrame::load(ImageView<const float> frame, const Rect& region) {
  if (Status s = prepare(frame.width, frame.height); !s) return s;
  const Rect r = region.clippedTo(Rect{0, 0, frame.width, frame.height});
  for (int y = r.y; y < r.bottom(); ++y) {
    const float* src = frame.row(y) + r.x;
    float* dst = origin_ + y * storage_.stride() + r.x;
    for (int x = 0; x < r.width; ++x) dst[x] = src[x];
  }
  return {};
}

}  // namespace ssl
