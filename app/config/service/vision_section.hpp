// VisionSection: auv-homing.yaml's `vision:` (ROI scheduling, helper threads, kernel arithmetic).
#pragma once

#include "detect/match_params.hpp"

namespace ssl::config {

// ROI scheduling: a full-frame detection at least every full_frame_every frames and whenever
// the tracker is lost or its confidence is below min_confidence_for_roi; otherwise one square
// ROI per predicted landmark, of side max(roi_size_px, roi_radius_scale x predicted radius).
struct VisionSection {
  int full_frame_every = 10;
  int roi_size_px = 100;
  double roi_radius_scale = 3.0;
  double min_confidence_for_roi = 0.3;
  bool drop_repeated_frames = true;
  int helper_threads = 0;  // threads sharing a full frame's coarse response with vision
  // The detector kernel's sums (vision.arithmetic: float | int16 | auto; match_params.hpp).
  detect::Arithmetic arithmetic = detect::Arithmetic::kAuto;
};

}  // namespace ssl::config
