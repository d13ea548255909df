// ImageView<T>: a non-owning strided view of a 2-D single-channel image.
#pragma once

#include <cassert>
#include <cstddef>
#include <type_traits>

namespace ssl {

// Pixel (x, y) is at data[y * stride + x]; stride is in elements, not bytes, and may exceed
// width (padding, or a view into a larger image). Coordinates follow OpenCV: (0, 0) is the
// centre of the top-left pixel, x to the right, y down.
template <typename T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;

  [[nodiscard]] bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
  [[nodiscard]] T* row(int y) const {
    assert(y >= 0 && y < height);
    return data + static_cast<std::ptrdiff_t>(y) * stride;
  }
  [[nodiscard]] T& at(int x, int y) const {
    assert(x >= 0 && x < width);
    return row(y)[x];
  }
  // A sub-rectangle sharing the same memory; the caller keeps it inside the image.
  [[nodiscard]] ImageView sub(int x0, int y0, int w, int h) const {
    assert(x0 >= 0 && y0 >= 0 && x0 + w <= width && y0 + h <= height);
    return ImageView{data + static_cast<std::ptrdiff_t>(y0) * stride + x0, w, h, stride};
  }
  // Implicit T -> const T view conversion.
  operator ImageView<const T>() const  // NOLINT(google-explicit-constructor)
      requires(!std::is_const_v<T>) {
    return ImageView<const T>{data, width, height, stride};
  }
};

}  // namespace ssl
