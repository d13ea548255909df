// PaddedFrame: the float copy of a camera frame that the SSL kernel reads, with margins.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "base/result.hpp"
#include "ssl/rect.hpp"

namespace ssl {

// The kernel's windows reach up to `margin` pixels beyond the pixel they score, and it
// computes whole vector blocks past the right end of a row. Rather than bounds-checking
// every load, the float image sits inside a zero-filled margin: a window may read there, and
// the outputs whose windows left the image are discarded afterwards (see match_kernel.hpp).
// Rows start 64-byte aligned, so vertical taps (whole-row offsets) stay aligned.
class PaddedFrame {
 public:
  // Margin on every side (>= the largest window + 1) and extra columns on the right for the
  // kernel's block overrun.
  static constexpr int kMargin = 48;
  static constexpr int kRightSlack = 64;

  PaddedFrame() = default;
  // Sizes the buffer once for frames up to max_width x max_height (allocates).
  PaddedFrame(int max_width, int max_height);

  // Converts the pixels of `frame` inside `region` (clipped to the frame) to float, leaving
  // every other pixel as it was. Allocates nothing. Fails if the frame exceeds the size
  // given at construction.
  Status load(ImageView<const std::uint8_t> frame, const Rect& region);
  Status load(ImageView<const std::uint8_t> frame) {
    return load(frame, Rect{0, 0, frame.width, frame.height});
  }
  // Float input (already converted), same rules.
  Status load(ImageView<const float> frame, const Rect& region);

  // The image area (width x height of the last loaded frame); reading up to kMargin pixels
  // outside it (and kMargin + kRightSlack to the right) is valid memory.
  [[nodiscard]] ImageView<const float> view() const { return view_; }
  [[nodiscard]] int width() const { return view_.width; }
  [[nodiscard]] int height() const { return view_.height; }
  [[nodiscard]] int maxWidth() const { return max_width_; }
  [[nodiscard]] int maxHeight() const { return max_height_; }

 private:
  Status prepare(int width, int height);
  Image<float> storage_;
  ImageView<const float> view_{};
  float* origin_ = nullptr;
  int max_width_ = 0;
  int max_height_ = 0;
};

}  // namespace ssl
