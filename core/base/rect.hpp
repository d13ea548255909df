// Rect: an axis-aligned pixel rectangle (ROI), half-open: [x, x + width) x [y, y + height).
#pragma once

#include <algorithm>

namespace ssl {

struct Rect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  [[nodiscard]] int right() const { return x + width; }
  [[nodiscard]] int bottom() const { return y + height; }
  [[nodiscard]] bool contains(int px, int py) const {
    return px >= x && px < right() && py >= y && py < bottom();
  }
  // The intersection (empty when they do not overlap).
  [[nodiscard]] Rect clippedTo(const Rect& other) const {
    const int x0 = std::max(x, other.x);
    const int y0 = std::max(y, other.y);
    const int x1 = std::min(right(), other.right());
    const int y1 = std::min(bottom(), other.bottom());
    return x1 > x0 && y1 > y0 ? Rect{x0, y0, x1 - x0, y1 - y0} : Rect{};
  }
  [[nodiscard]] Rect grownBy(int margin) const {
    return Rect{x - margin, y - margin, width + 2 * margin, height + 2 * margin};
  }
  friend bool operator==(const Rect&, const Rect&) = default;
};

}  // namespace ssl
