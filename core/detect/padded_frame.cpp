// PaddedFrame: conversion of a frame into margin-padded float and int16 planes.
#include "detect/padded_frame.hpp"

#include <string>

namespace ssl::detect {

PaddedFrame::PaddedFrame(int max_width, int max_height)
    : max_width_(max_width), max_height_(max_height) {
  // A width that is a multiple of 32 elements makes both planes' strides equal in elements
  // (so one table of tap offsets serves both) and keeps every row of both aligned.
  const int width = (max_width + 2 * kMargin + kRightSlack + 31) / 32 * 32;
  const int height = max_height + 2 * kMargin;
  storage_.reset(width, height, 0.0F);
  storage16_.reset(width, height, 0);
  origin_ = storage_.data() + kMargin * storage_.stride() + kMargin;
  origin16_ = storage16_.data() + kMargin * storage16_.stride() + kMargin;
  static_assert((kMargin * sizeof(std::int16_t)) % 64 == 0, "margin keeps rows aligned");
}

Status PaddedFrame::prepare(int width, int height) {
  if (width <= 0 || height <= 0 || width > max_width_ || height > max_height_) {
    return Error{"frame " + std::to_string(width) + "x" + std::to_string(height) +
                 " does not fit the detector workspace (" + std::to_string(max_width_) + "x" +
                 std::to_string(max_height_) + ")"};
  }
  view_ = ImageView<const float>{origin_, width, height, storage_.stride()};
  view16_ = ImageView<const std::int16_t>{origin16_, width, height, storage16_.stride()};
  return {};
}

Status PaddedFrame::load(ImageView<const std::uint8_t> frame, const Rect& region) {
  if (Status s = prepare(frame.width, frame.height); !s) return s;
  const Rect r = region.clippedTo(Rect{0, 0, frame.width, frame.height});
  for (int y = r.y; y < r.bottom(); ++y) {
    const std::uint8_t* src = frame.row(y) + r.x;
    float* dst = origin_ + y * storage_.stride() + r.x;
    std::int16_t* dst16 = origin16_ + y * storage16_.stride() + r.x;
    for (int x = 0; x < r.width; ++x) {
      dst[x] = static_cast<float>(src[x]);
      dst16[x] = static_cast<std::int16_t>(src[x]);
    }
  }
  has_int16_ = true;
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
  has_int16_ = false;
  return {};
}

}  // namespace ssl::detect
