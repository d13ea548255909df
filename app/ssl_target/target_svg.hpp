// True-scale SVG of a target: the patterns as nested circles, a scale bar and the geometry.
#pragma once

#include <ostream>

#include "base/result.hpp"
#include "target/target.hpp"

namespace ssl::app {

// Bands narrower than this (mm) are not drawn: printers cannot resolve them and the
// detector never sees them (they alias to grey from any useful range).
inline constexpr double kMinRadius_mm = 0.2;
// White kept between the patterns and the legend (mm): the detector's windows extend past
// a pattern's outer edge and need plain paper there.
inline constexpr double kLegendClearance_mm = 10.0;
// Printers cannot print to the edge of the sheet: nothing is placed closer than this (mm).
inline constexpr double kPageMargin_mm = 5.0;
// Length of the scale bar (mm), ticked every 10 mm.
inline constexpr double kScaleBar_mm = 100.0;

// Writes the target as an SVG at true scale (width/height in mm, viewBox in mm, origin at
// the sheet's top-left corner). Each pattern is drawn from the outside in as discs of radius
// R * sqrt(p)^k, k = 0, 1, ... (ink for even k, paper for odd k) down to kMinRadius_mm.
// The scale bar and the geometry as text go in the larger free margin above or below the
// patterns; fails (writing nothing) when neither margin can hold them.
Status writeTargetSvg(const TargetGeometry& target, std::ostream& out);

}  // namespace ssl::app
