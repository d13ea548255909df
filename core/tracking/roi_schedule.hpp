// scheduleFrame: where the detector searches the next frame, in full or in ROIs (issue 6).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "base/rect.hpp"
#include "tracking/track_estimate.hpp"

namespace ssl::tracking {

// A full frame at least every full_frame_every frames and whenever the track is not
// kTracking with at least min_roi_confidence; otherwise one square ROI per pattern the
// tracker predicts in the image (RoiHint), of side max(roi_size_px, roi_radius_scale x
// predicted radius + 4 sigma), clipped to the frame.
struct RoiScheduleConfig {
  int full_frame_every = 10;  // >= 1
  int roi_size_px = 100;
  double roi_radius_scale = 3.0;
  double min_roi_confidence = 0.3;
};

struct FrameSchedule {
  bool full_frame = true;
  int num_rois = 0;            // 0 when full_frame
  std::array<Rect, 3> rois{};  // [0, num_rois): the ROIs to search
  [[nodiscard]] std::span<const Rect> activeRois() const noexcept {
    return {rois.data(), static_cast<std::size_t>(num_rois)};
  }
};

// The ROIs around the hints that are in the image, in hint order, into rois; returns how
// many. A square clipped to [0, width) x [0, height) to less than 8 px on a side is left out.
[[nodiscard]] int roisAroundHints(std::span<const RoiHint, 3> hints,
                                  const RoiScheduleConfig& config, int width, int height,
                                  std::array<Rect, 3>& rois) noexcept;

// The search of frame number frame_index (0, 1, ... over the frames searched) given the
// tracker's latest estimate: full on the full_frame_every beat, without a confident track, or
// when no ROI survives the clipping; else the ROIs.
[[nodiscard]] FrameSchedule scheduleFrame(std::uint64_t frame_index, const TrackEstimate& estimate,
                                          const RoiScheduleConfig& config, int width,
                                          int height) noexcept;

}  // namespace ssl::tracking
