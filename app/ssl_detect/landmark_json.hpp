// ssl-detect's output: one JSON object per image (JSON Lines), and the string escaper it uses.
#pragma once

#include <string>
#include <string_view>

#include "ssl/landmark.hpp"

namespace ssl::app {

// `text` as a quoted JSON string. Quote, backslash and control characters are escaped
// (\n, \t, ... or \u00XX); valid UTF-8 passes through; bytes that are not valid UTF-8
// (file names are arbitrary bytes) become U+FFFD, so the output is always valid JSON.
std::string jsonString(std::string_view text);

// A number for JSON with `decimals` digits after the point ("%.*f"); non-finite values
// (which JSON cannot represent) are written as null.
std::string jsonNumber(double value, int decimals);

// {"image": ..., "width": W, "height": H, "landmarks": [{"x", "y", "score", "radius_px",
// "profile_fit", "window", "role"}, ...]} on one line, no trailing newline. Landmarks in
// list order (the detector's: strongest first). Coordinates and radius with 3 decimals,
// score and profile_fit with 4.
std::string landmarksJson(std::string_view image, int width, int height,
                          const LandmarkList& landmarks);

}  // namespace ssl::app
