// ssl-detect's command line: parsing argv into DetectOptions, and the detector it selects.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/rect.hpp"
#include "base/result.hpp"
#include "detect/detector.hpp"

namespace ssl::app {

// The --help text (documents every option and its default).
const char* detectUsage();

struct DetectOptions {
  std::optional<std::string> camera_file;  // --camera: ROS camera_info YAML
  std::optional<std::string> target_file;  // --target: target YAML (default: the A3 target)
  std::optional<int> window;               // --window: taps, in [2, kMaxWindow]
  bool single_scale = false;               // --single-scale: the paper's detector
  std::optional<float> threshold;          // --threshold: >= 0
  std::vector<Rect> rois;                  // --roi (repeatable); empty = whole image
  std::optional<std::string> debug_dir;    // --debug-out
  std::optional<std::string> sample_path;  // --sample: render a frame there, then detect
  std::vector<std::string> images;         // positional arguments, in order
  bool help = false;
  bool version = false;
};

// Parses the arguments after argv[0]. Options may come in any order and mixed with images;
// "--" ends the options (for file names starting with '-'). Errors are one line naming the
// argument: "--roi '1,2,3': expected x,y,w,h (integers, x, y >= 0, w, h > 0)". With --help or
// --version nothing else is required; otherwise at least one IMAGE or --sample is.
Result<DetectOptions> parseDetectOptions(std::span<const std::string_view> args);

// The detector configuration the options select: DetectorConfig{} (multi-scale, normalised
// score) unless --single-scale (paper_mode, paper.window = --window or 40); --window alone
// restricts the multi-scale response to that one window; --threshold sets the threshold of
// the selected mode.
detect::DetectorConfig detectorConfig(const DetectOptions& options);

// Parses "x,y,w,h"; nothing if malformed.
std::optional<Rect> parseRoi(std::string_view text);

}  // namespace ssl::app
