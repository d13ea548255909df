// ssl-detect --debug-out: the response map as a grey image and the landmark overlay in RGB.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "base/rect.hpp"
#include "target/landmark.hpp"

namespace ssl::app {

// The response map scaled to 0..255: the normalised score maps 0..1 to 0..255 (clamped);
// with `paper_mode` the raw M is scaled by its maximum over the image (all 0 if M <= 0
// everywhere). Only pixels inside `rois` (all pixels when empty) are shown, the rest are 0:
// the detector leaves the response outside the ROIs untouched.
Image<std::uint8_t> responseToGrey(ImageView<const float> response, bool paper_mode,
                                   std::span<const Rect> rois);

// The grey image as packed RGB (3 * width bytes per row, for io::writePngRgb) with, for each
// landmark, a circle of its estimated radius (when measured) and a cross at its centre,
// coloured by role: large red, small green, unknown yellow. Marks are clipped to the image.
std::vector<std::uint8_t> drawOverlay(ImageView<const std::uint8_t> grey,
                                      const LandmarkList& landmarks);

}  // namespace ssl::app
