// ssl-detect's output: one JSON object per image (JSON Lines), and the string escaper it uses.
#pragma once

#include <string>
#include <string_view>

#include "geometry/landmark_pose.hpp"
#include "target/landmark.hpp"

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
// With `pose` (ssl-detect --camera), a last field
//   "pose": {"case": 1|2|3, "bearing": [x, y, z], "range_m": r, "range_sigma_m": s,
//            "candidates": [{"q": [w, x, y, z], "t": [x, y, z], "reprojection_px": e,
//                            "outline_error": o}, ...],
//            "circle": {"pattern": "large"|"small",
//                       "solutions": [{"centre": [x, y, z], "normal": [x, y, z]}, ...]}}
// where q, t give the target frame in the camera frame (X_cam = R(q) X_target + t), best
// candidate first ("candidates" in case 3, and in case 2 when both outlines were measured);
// "circle" (case 1 with a measured outline) is the lone pattern's centre and plane normal
// (the target's +z), one or two solutions; {"case": 0} when nothing was seen.
std::string landmarksJson(std::string_view image, int width, int height,
                          const LandmarkList& landmarks,
                          const geometry::PoseEstimate* pose = nullptr);

// The "pose" object above.
std::string poseJson(const geometry::PoseEstimate& pose);

}  // namespace ssl::app
