// Peak finding on a response map: local maxima above a threshold, with sub-pixel centres.
#pragma once

#include <span>

#include "base/image_view.hpp"
#include "base/rect.hpp"

namespace ssl::detect {

struct Peak {
  float x = 0.0F;  // sub-pixel position (quadratic fit)
  float y = 0.0F;
  float value = 0.0F;
  int ix = 0;  // integer position of the maximum
  int iy = 0;
};

// Finds the pixels of `map` inside `region` that are >= threshold and strictly greater than
// every neighbour within `radius` pixels (ties: the first in raster order wins), refines
// each with a separable quadratic fit over its 3x3 neighbourhood (clamped to +-0.5 px; not
// along an axis where the region has no neighbour on one side), and
// writes up to out.size() of them, strongest first. Only neighbours inside `region` are
// compared (outside an ROI the map may hold stale values), so a pixel on the region's edge is
// compared against the neighbours the region has. Returns the number of peaks found (which may
// exceed out.size(); the excess is dropped and the caller can count it).
int findPeaks(ImageView<const float> map, const Rect& region, float threshold, int radius,
              std::span<Peak> out);

}  // namespace ssl::detect
