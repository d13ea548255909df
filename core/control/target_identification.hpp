// TargetIdentification: whether a tracked target may be given to the controller (scenario E).
#pragma once

#include <span>

namespace ssl::control {

// A lone landmark is what the target looks like from afar (only its large pattern is
// detectable there), and also what a single self-similar circle looks like from anywhere.
// The controller is given a track as its target only once two or more of its patterns have
// supported one update (the track is identified, until it is lost), or while it is not: as
// long as its small patterns are predicted too small to be detected (apparent radius below
// min_small_radius_px) or out of the image. A lone circle seen from where the target's small
// patterns would show is not homed on.
struct IdentificationConfig {
  bool enabled = true;
  double min_small_radius_px = 8.0;  // twice the tracker's marginal detectability (4 px)
};

// What the tracker predicts for one of the target's patterns in the coming frame.
struct PatternPrediction {
  bool small = false;     // one of the small patterns (not the large one)
  bool in_image = false;  // predicted in front of the camera, its centre in the image
  double radius_px = 0.0;
};

// The identification latch of one controller: set when a tracked update had two or more
// patterns supporting it, cleared whenever the track is not tracking. Pure: no clock, no
// allocation.
class TargetIdentification {
 public:
  TargetIdentification() = default;
  explicit TargetIdentification(const IdentificationConfig& config) : config_(config) {}

  // One controller step on the tracker's latest estimate: `tracking` (the track is
  // confirmed), the patterns that supported its last update, and its predicted patterns.
  // True when the track may be given to the controller as its target; false when it is not
  // tracking, or is withheld as not identified (tracking, unidentified, enabled, and a small
  // pattern predicted in the image at min_small_radius_px or more).
  [[nodiscard]] bool admit(bool tracking, int num_supported,
                           std::span<const PatternPrediction> patterns) noexcept;

  // Whether the current track has had two or more patterns supporting one update.
  [[nodiscard]] bool identified() const noexcept { return identified_; }
  [[nodiscard]] const IdentificationConfig& config() const noexcept { return config_; }

 private:
  IdentificationConfig config_;
  bool identified_ = false;
};

}  // namespace ssl::control
