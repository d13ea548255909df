// PaddedFrame: the copies of a camera frame that the SSL kernel reads, with margins.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "base/rect.hpp"
#include "base/result.hpp"

namespace ssl::detect {

// The kernel's windows reach up to `kMargin` pixels beyond the pixel they score, and it
// computes whole vector blocks past the right end of a row. Rather than bounds-checking
// every load, the image sits inside a zero-filled margin: a window may read there, and the
// outputs whose windows left the image are discarded afterwards (see match_kernel.hpp).
//
// Two planes with the same geometry (element stride, margins): float (the design's kernel
// input, and what the profile check samples) and, for 8-bit frames, int16 (the exact integer
// kernel: |differences| of 8-bit values summed over <= 47 taps fit in 16 bits, and the
// integer vector ops do twice the pixels per instruction). Rows start 128-byte aligned in
// the float plane and 64-byte aligned in the int16 plane, so vertical taps (whole-row
// offsets) are aligned loads in both.
class PaddedFrame {
 public:
  // Margin on every side (> the largest window) and extra columns on the right for the
  // kernel's block overrun. 64 elements keep the image origin aligned in both planes.
  static constexpr int kMargin = 64;
  static constexpr int kRightSlack = 64;

  PaddedFrame() = default;
  // Sizes the buffers once for frames up to max_width x max_height (allocates).
  PaddedFrame(int max_width, int max_height);

  // Converts the pixels of `frame` inside `region` (clipped to the frame) into both planes,
  // leaving every other pixel as it was. Allocates nothing. Fails if the frame exceeds the
  // size given at construction.
  Status load(ImageView<const std::uint8_t> frame, const Rect& region);
  Status load(ImageView<const std::uint8_t> frame) {
    return load(frame, Rect{0, 0, frame.width, frame.height});
  }
  // Float input (already converted): fills the float plane only; the integer kernel is then
  // unavailable until the next 8-bit load (hasInt16() is false).
  Status load(ImageView<const float> frame, const Rect& region);

  // The image area (width x height of the last loaded frame); reading up to kMargin pixels
  // outside it (and kMargin + kRightSlack to the right) is valid memory.
  [[nodiscard]] ImageView<const float> view() const { return view_; }
  [[nodiscard]] ImageView<const std::int16_t> view16() const { return view16_; }
  [[nodiscard]] bool hasInt16() const { return has_int16_; }
  [[nodiscard]] int width() const { return view_.width; }
  [[nodiscard]] int height() const { return view_.height; }
  [[nodiscard]] int maxWidth() const { return max_width_; }
  [[nodiscard]] int maxHeight() const { return max_height_; }

 private:
  Status prepare(int width, int height);
  Image<float> storage_;
  Image<std::int16_t> storage16_;
  ImageView<const float> view_{};
  ImageView<const std::int16_t> view16_{};
  float* origin_ = nullptr;
  std::int16_t* origin16_ = nullptr;
  int max_width_ = 0;
  int max_height_ = 0;
  bool has_int16_ = false;
};

}  // namespace ssl::detect
