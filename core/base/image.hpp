// Image<T>: an owning single-channel image with 64-byte aligned rows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "base/image_view.hpp"

namespace ssl {

// Rows start on 64-byte boundaries (one cache line, one AVX-512 vector) because the SSL
// kernel's loads are whole-row offsets: aligned rows keep the vertical taps aligned.
template <typename T>
class Image {
 public:
  static constexpr std::size_t kAlignBytes = 64;

  Image() = default;
  Image(int width, int height, T fill = T{}) { reset(width, height, fill); }

  Image(const Image& other) { *this = other; }
  Image& operator=(const Image& other) {
    if (this != &other) {
      reset(other.width_, other.height_);
      for (int y = 0; y < height_; ++y) std::copy_n(other.view().row(y), width_, view().row(y));
    }
    return *this;
  }
  Image(Image&&) noexcept = default;
  Image& operator=(Image&&) noexcept = default;
  ~Image() = default;

  // Allocates (only when the size grows) and fills. Not for the per-frame path: size images
  // once at start-up.
  void reset(int width, int height, T fill = T{}) {
    constexpr std::ptrdiff_t kPerLine = kAlignBytes / sizeof(T) > 0 ? kAlignBytes / sizeof(T) : 1;
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    stride_ = (width_ + kPerLine - 1) / kPerLine * kPerLine;
    const std::size_t count = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height_);
    if (count > capacity_) {
      data_.reset(
          static_cast<T*>(::operator new[](count * sizeof(T), std::align_val_t{kAlignBytes})));
      capacity_ = count;
    }
    std::fill_n(data_.get(), count, fill);
  }

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::ptrdiff_t stride() const { return stride_; }
  [[nodiscard]] bool empty() const { return width_ == 0 || height_ == 0; }
  [[nodiscard]] T* data() { return data_.get(); }
  [[nodiscard]] const T* data() const { return data_.get(); }
  [[nodiscard]] T& at(int x, int y) { return view().at(x, y); }
  [[nodiscard]] const T& at(int x, int y) const { return view().at(x, y); }

  [[nodiscard]] ImageView<T> view() { return {data_.get(), width_, height_, stride_}; }
  [[nodiscard]] ImageView<const T> view() const { return {data_.get(), width_, height_, stride_}; }

 private:
  struct AlignedDelete {
    void operator()(T* p) const { ::operator delete[](p, std::align_val_t{kAlignBytes}); }
  };
  std::unique_ptr<T[], AlignedDelete> data_;
  std::size_t capacity_ = 0;
  int width_ = 0;
  int height_ = 0;
  std::ptrdiff_t stride_ = 0;
};

}  // namespace ssl
