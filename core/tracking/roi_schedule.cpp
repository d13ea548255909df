// scheduleFrame: full frames on a beat or without a confident track; else ROIs around the hints.
#include "tracking/roi_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace ssl::tracking {

int roisAroundHints(std::span<const RoiHint, 3> hints, const RoiScheduleConfig& config, int width,
                    int height, std::array<Rect, 3>& rois) noexcept {
  int n = 0;
  for (const RoiHint& h : hints) {
    if (!h.in_image) continue;
    const double side = std::max(static_cast<double>(config.roi_size_px),
                                 config.roi_radius_scale * h.radius_px + 4.0 * h.sigma_px);
    const int half = static_cast<int>(std::ceil(0.5 * side));
    const int cx = static_cast<int>(std::lround(h.centre_px.x()));
    const int cy = static_cast<int>(std::lround(h.centre_px.y()));
    const int x0 = std::clamp(cx - half, 0, width);
    const int y0 = std::clamp(cy - half, 0, height);
    const int x1 = std::clamp(cx + half, 0, width);
    const int y1 = std::clamp(cy + half, 0, height);
    if (x1 - x0 < 8 || y1 - y0 < 8) continue;
    rois[static_cast<std::size_t>(n++)] = Rect{x0, y0, x1 - x0, y1 - y0};
  }
  return n;
}

FrameSchedule scheduleFrame(std::uint64_t frame_index, const TrackEstimate& estimate,
                            const RoiScheduleConfig& config, int width, int height) noexcept {
  FrameSchedule s;
  s.full_frame = frame_index % static_cast<std::uint64_t>(config.full_frame_every) == 0 ||
                 estimate.status != TrackStatus::kTracking ||
                 estimate.confidence < config.min_roi_confidence;
  s.num_rois = s.full_frame ? 0 : roisAroundHints(estimate.roi, config, width, height, s.rois);
  if (s.num_rois == 0) s.full_frame = true;
  return s;
}

}  // namespace ssl::tracking
