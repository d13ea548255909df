// Detector: frame in, landmarks out (response kernel, peaks, radius and verification, roles).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "base/rect.hpp"
#include "base/result.hpp"
#include "detect/match_params.hpp"
#include "detect/padded_frame.hpp"
#include "detect/parallel_for.hpp"
#include "detect/peaks.hpp"
#include "detect/radius_estimator.hpp"
#include "detect/role_assigner.hpp"
#include "target/landmark.hpp"
#include "target/target.hpp"

namespace ssl::detect {

struct DetectorConfig {
  // Multi-scale, 8-direction, contrast-normalised response (the default; match_params.hpp).
  // p is taken from the target.
  ResponseParams response{};
  // Peaks of the normalised score below this are ignored. The score is contrast-free, so one
  // value works from bright to dim water.
  float threshold = 0.12F;
  // A candidate is kept only if its radial profile fits the self-similar pattern at least
  // this well (RadiusEstimate::fit): what rejects circles, rings, corners and texture.
  float min_profile_fit = 0.60F;
  // ... and its interior averages between ink and paper (RadiusEstimate::inner_level) within
  // this distance of one half: a self-similar pattern keeps its bands all the way in, a
  // nested shape or a disc does not.
  float max_inner_level_offset = 0.3F;
  // Local-maximum neighbourhood (pixels) for peaks.
  int peak_radius = 3;
  // At most this many peaks per frame are verified (the strongest).
  int max_candidates = 64;
  // Full frames are searched coarse-to-fine: the response on every coarse_row_step-th row,
  // its peaks above coarse_threshold_factor * threshold, then the full response in an 11x11
  // window around each (1 disables: every row). ROI frames are always computed in full.
  int coarse_row_step = 3;
  float coarse_threshold_factor = 0.7F;

  // The response's noise floor (match_params.hpp) is at least this many times the noise
  // sigma measured in the frame (0 disables the adaptation).
  float noise_floor_per_sigma = 2.5F;
  // Largest apparent radius searched (pixels).
  float max_radius_px = 240.0F;

  // The paper's detector instead: M with one window (MatchParams), 4 directions, peaks of the
  // raw M above `paper_threshold` (grey levels), no profile verification. For reference runs.
  bool paper_mode = false;
  MatchParams paper{};
  float paper_threshold = 20.0F;
};

// Owns every buffer it needs, sized at create() for the largest frame: detect() allocates
// nothing and returns errors as values.
class Detector {
 public:
  static Result<Detector> create(const DetectorConfig& config, const TargetGeometry& target,
                                 int max_width, int max_height);

  // Detects landmarks in `frame`, in the whole frame when `rois` is empty, else only inside
  // the ROIs (clipped to the frame; overlapping ROIs are fine). Fills `out` strongest first,
  // with roles assigned over all landmarks found.
  Status detect(ImageView<const std::uint8_t> frame, std::span<const Rect> rois, LandmarkList& out);

  // Threads for a full frame's coarse response (nullptr, the default: the calling thread
  // does it all). The landmarks are the same either way, bit for bit: the bands are rows
  // the serial pass computes too, and each is written by one thread. Not owned; must outlive
  // the detect() calls.
  void setParallel(ParallelFor* parallel) { parallel_ = parallel; }

  // A full frame's coarse pass is cut into this many bands of rows, claimed one at a time by
  // the threads of the ParallelFor: small enough that a thread which is late to start (or is
  // preempted) leaves little for the others to wait for.
  static constexpr int kCoarseBands = 8;

  // The response map of the last detect() (score, or M in paper mode), for debugging.
  [[nodiscard]] ImageView<const float> response() const { return score_.view(); }
  [[nodiscard]] const DetectorConfig& config() const { return config_; }
  // Peaks rejected by the profile check in the last detect() (diagnostics).
  [[nodiscard]] int rejectedCandidates() const { return rejected_; }
  // Noise sigma (grey levels) measured in the last detect().
  [[nodiscard]] float noiseSigma() const { return noise_sigma_; }

 private:
  Detector(const DetectorConfig& config, const TargetGeometry& target, int max_width,
           int max_height);

  DetectorConfig config_;
  TargetGeometry target_;
  PaddedFrame frame_;
  Image<float> score_;
  Image<std::uint8_t> scale_;
  RadiusEstimator radius_;
  std::array<Peak, 64> peaks_{};
  std::array<Rect, 64> refine_rois_{};
  ParallelFor* parallel_ = nullptr;
  int rejected_ = 0;
  float noise_sigma_ = 0.0F;

  static constexpr int kNoiseSampleStep = 3;
  static constexpr int kRefineHalf = 5;  // refine windows are 11x11 around coarse peaks
  Status coarseResponse(const ResponseParams& params, const Rect& full, ImageView<float> score,
                        ImageView<std::uint8_t> scale);
  static float estimateNoise(ImageView<const std::uint8_t> frame, std::span<const Rect> regions);
};

}  // namespace ssl::detect
