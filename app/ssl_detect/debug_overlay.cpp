// Debug images for ssl-detect: response scaling and simple raster drawing (no graphics library).
#include "ssl_detect/debug_overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ssl::app {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

Rgb roleColour(LandmarkRole role) {
  switch (role) {
    case LandmarkRole::kLarge:
      return {255, 0, 0};
    case LandmarkRole::kSmall:
      return {0, 255, 0};
    case LandmarkRole::kUnknown:
      break;
  }
  return {255, 255, 0};
}

class RgbCanvas {
 public:
  RgbCanvas(std::vector<std::uint8_t>& rgb, int width, int height)
      : rgb_(rgb), width_(width), height_(height) {}

  void plot(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                            static_cast<std::size_t>(x)) *
                           3;
    std::copy(c.begin(), c.end(), rgb_.begin() + static_cast<std::ptrdiff_t>(at));
  }
  // A 2-px wide mark reads at any zoom level without hiding the pattern.
  void dot(double x, double y, const Rgb& c) {
    const int ix = static_cast<int>(std::lround(x));
    const int iy = static_cast<int>(std::lround(y));
    plot(ix, iy, c);
    plot(ix + 1, iy, c);
    plot(ix, iy + 1, c);
    plot(ix + 1, iy + 1, c);
  }
  void circle(double cx, double cy, double r, const Rgb& c) {
    // Steps of about half a pixel along the circumference leave no gaps.
    const int steps = std::max(16, static_cast<int>(std::ceil(4.0 * std::numbers::pi * r)));
    for (int k = 0; k < steps; ++k) {
      const double a = 2.0 * std::numbers::pi * k / steps;
      dot(cx + r * std::cos(a) - 0.5, cy + r * std::sin(a) - 0.5, c);
    }
  }
  void cross(double cx, double cy, double arm, const Rgb& c) {
    const int n = static_cast<int>(std::ceil(arm));
    for (int d = -n; d <= n; ++d) {
      dot(cx + d - 0.5, cy - 0.5, c);
      dot(cx - 0.5, cy + d - 0.5, c);
    }
  }

 private:
  std::vector<std::uint8_t>& rgb_;
  int width_;
  int height_;
};

}  // namespace

Image<std::uint8_t> responseToGrey(ImageView<const float> response, bool paper_mode,
                                   std::span<const Rect> rois) {
  Image<std::uint8_t> out(response.width, response.height, 0);
  const Rect full{0, 0, response.width, response.height};
  const std::span<const Rect> regions = rois.empty() ? std::span<const Rect>(&full, 1) : rois;
  float scale = 255.0F;
  if (paper_mode) {
    float max_m = 0.0F;
    for (const Rect& roi : regions) {
      const Rect r = roi.clippedTo(full);
      for (int y = r.y; y < r.bottom(); ++y) {
        for (int x = r.x; x < r.right(); ++x) {
          const float v = response.at(x, y);
          if (std::isfinite(v)) max_m = std::max(max_m, v);
        }
      }
    }
    scale = max_m > 0.0F ? 255.0F / max_m : 0.0F;
  }
  for (const Rect& roi : regions) {
    const Rect r = roi.clippedTo(full);
    for (int y = r.y; y < r.bottom(); ++y) {
      for (int x = r.x; x < r.right(); ++x) {
        const float v = response.at(x, y);
        const float g = std::isfinite(v) ? std::clamp(v * scale, 0.0F, 255.0F) : 0.0F;
        out.at(x, y) = static_cast<std::uint8_t>(std::lround(g));
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> drawOverlay(ImageView<const std::uint8_t> grey,
                                      const LandmarkList& landmarks) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(grey.width) *
                                static_cast<std::size_t>(grey.height) * 3);
  for (int y = 0; y < grey.height; ++y) {
    const std::uint8_t* row = grey.row(y);
    std::uint8_t* dst =
        rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(grey.width) * 3;
    for (std::size_t x = 0; x < static_cast<std::size_t>(grey.width); ++x) {
      dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = row[x];
    }
  }
  RgbCanvas canvas(rgb, grey.width, grey.height);
  for (const Landmark& l : landmarks) {
    const Rgb c = roleColour(l.role);
    const double r = static_cast<double>(l.radius_px);
    if (r > 0.0 && std::isfinite(r)) {
      canvas.circle(static_cast<double>(l.x), static_cast<double>(l.y), r, c);
    }
    canvas.cross(static_cast<double>(l.x), static_cast<double>(l.y),
                 std::clamp(0.25 * r, 4.0, 12.0), c);
  }
  return rgb;
}

}  // namespace ssl::app
