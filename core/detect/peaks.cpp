// Local-maximum peak finding with quadratic sub-pixel refinement.
#include "detect/peaks.hpp"

#include <algorithm>

namespace ssl::detect {
namespace {

// Vertex of the parabola through (-1, a), (0, b), (1, c), clamped to half a pixel.
float parabolaOffset(float a, float b, float c) {
  const float denom = a - 2.0F * b + c;
  if (denom >= 0.0F) return 0.0F;  // not a maximum (flat or convex)
  return std::clamp(0.5F * (a - c) / denom, -0.5F, 0.5F);
}

// Only neighbours inside `clip` count: outside an ROI the map holds other frames' values.
bool isLocalMax(ImageView<const float> map, const Rect& clip, int x, int y, int radius) {
  const float v = map.at(x, y);
  const int x0 = std::max(clip.x, x - radius);
  const int x1 = std::min(clip.right() - 1, x + radius);
  const int y0 = std::max(clip.y, y - radius);
  const int y1 = std::min(clip.bottom() - 1, y + radius);
  for (int yy = y0; yy <= y1; ++yy) {
    const float* row = map.row(yy);
    for (int xx = x0; xx <= x1; ++xx) {
      if (xx == x && yy == y) continue;
      // Earlier pixels in raster order must be strictly lower, later ones lower or equal, so
      // a plateau yields exactly one peak.
      const bool before = yy < y || (yy == y && xx < x);
      if (before ? row[xx] >= v : row[xx] > v) return false;
    }
  }
  return true;
}

}  // namespace

int findPeaks(ImageView<const float> map, const Rect& region, float threshold, int radius,
              std::span<Peak> out) {
  const Rect r = region.clippedTo(Rect{0, 0, map.width, map.height});
  int found = 0;
  int kept = 0;
  for (int y = r.y; y < r.bottom(); ++y) {
    const float* row = map.row(y);
    for (int x = r.x; x < r.right(); ++x) {
      if (row[x] < threshold || !isLocalMax(map, r, x, y, radius)) continue;
      ++found;
      Peak p;
      p.ix = x;
      p.iy = y;
      p.value = row[x];
      // No refinement along an axis where the region has no neighbour: the parabola needs
      // both sides (a missing one would push the vertex half a pixel outwards).
      const bool has_x = x > r.x && x + 1 < r.right();
      const bool has_y = y > r.y && y + 1 < r.bottom();
      p.x = static_cast<float>(x) + (has_x ? parabolaOffset(row[x - 1], row[x], row[x + 1]) : 0.0F);
      p.y = static_cast<float>(y) +
            (has_y ? parabolaOffset(map.at(x, y - 1), row[x], map.at(x, y + 1)) : 0.0F);
      // Keep the strongest out.size(): insertion into a small sorted array.
      const auto cap = static_cast<int>(out.size());
      if (kept < cap || (cap > 0 && p.value > out[static_cast<std::size_t>(cap - 1)].value)) {
        int i = std::min(kept, cap - 1);
        while (i > 0 && out[static_cast<std::size_t>(i - 1)].value < p.value) {
          out[static_cast<std::size_t>(i)] = out[static_cast<std::size_t>(i - 1)];
          --i;
        }
        out[static_cast<std::size_t>(i)] = p;
        kept = std::min(kept + 1, cap);
      }
    }
  }
  return found;
}

}  // namespace ssl::detect
