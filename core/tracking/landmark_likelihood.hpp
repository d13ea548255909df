// LandmarkLikelihood: how well one particle's predicted patterns explain a frame's landmarks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "target/landmark.hpp"
#include "tracking/target_projector.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::tracking {

// A landmark prepared for the likelihood (the filter fills these once per update).
struct Observation {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double log_radius = 0.0;
  bool has_radius = false;  // the detector measured a radius (radius_px > 0)
  // The outline's axes matrix over its major axis (outline_ellipse.hpp), when the detector
  // measured a minor axis.
  Eigen::Matrix2d shape = Eigen::Matrix2d::Identity();
  bool has_shape = false;
  LandmarkRole role = LandmarkRole::kUnknown;
};

struct ObservationSet {
  std::array<Observation, LandmarkList::kCapacity> items{};
  int count = 0;
};

// The model. Each pattern i that the particle predicts detectable (probability d_i, see
// ProjectedPattern) produces at most one landmark, near its predicted centre and radius; a
// landmark comes from at most one pattern, or from clutter: false landmarks arrive at
// false_landmarks_per_frame (lambda) per frame, uniform over the image (area A) and over log
// radius (kClutterLogRadiusRange). Against "every landmark is clutter", landmark j explaining
// pattern i weighs
//   r_ij = A N2(x_j - u_i; sigma_px) * kClutterLogRadiusRange N(log r_j - log rhat_i; sigma_r)
//          * role_ij / lambda,
// and the likelihood ratio of the frame is the sum over every matching of patterns to
// distinct landmarks (unmatched patterns missed, unmatched landmarks clutter) of
//   prod_{matched i} d_i r_ij  prod_{unmatched i} (1 - d_i).
// With three patterns that sum is exact in O(landmarks): it is the product of per-pattern
// sums (1 - d_i) + d_i sum_j r_ij minus the terms in which one landmark serves two or three
// patterns (inclusion-exclusion with sum_j r_aj r_bj and sum_j r_0j r_1j r_2j). The
// exclusion matters: without it, a pose that lines two patterns up behind one landmark (the
// target seen edge-on, or a scale error) is rewarded twice for it (measured: without it, a
// lone landmark at 8 m counted as supporting two patterns of a track at half the range).
// Why this form:
//  - no assumed order: every landmark is tried against every pattern;
//  - false landmarks: a landmark far from every pattern contributes ~0 to every term, so it
//    neither helps nor hurts any particle (the outlier term of the mixture);
//  - missed detections: a pattern with no landmark costs (1 - d_i), not zero;
//  - roles are evidence, not truth: role_ij = 2 (1 - e) when the landmark's role is the
//    pattern's, 2 e when it is the other one, 1 when unknown (against clutter that says large
//    or small equally often), e = role_error_probability;
//  - radii: the apparent radius measures each pattern's depth independently, which is what
//    tells the large pattern from a small one and the P3P mirror solutions apart;
//  - outlines (TrackerConfig::outline_sigma): a factor exp(-|S_j - S_i|^2 / (4 sigma_s^2)) on
//    r_ij, S the axes matrix over the major axis, where both shapes are known;
//  - negative information: a particle that puts a detectable pattern where nothing was seen
//    loses (1 - d_i) against one that puts it out of view, so an empty frame is evidence too.
// The posterior probability that pattern i was detected (the matchings in which it is
// matched, over the total) is what counts a pattern as supported.
class LandmarkLikelihood {
 public:
  // Clutter radii: uniform in log radius over [2 px, 200 px].
  static constexpr double kClutterLogRadiusRange = 4.605170185988091;  // log(100)

  LandmarkLikelihood(const TrackerConfig& config, int image_width, int image_height) noexcept;

  // Log likelihood ratio of the observations given the particle's patterns. When
  // `detected_posterior` is given it receives, per pattern, the probability that one of the
  // landmarks is that pattern's detection. Allocates nothing.
  // When `best_pattern` is given, entry j (for the first kAssociated observations) receives
  // the pattern that explains observation j best, if that explanation outweighs a miss
  // (d_i r_ij > 1 - d_i), else -1.
  static constexpr int kAssociated = 4;
  using BestPattern = std::array<std::int8_t, kAssociated>;
  [[nodiscard]] double logLikelihood(const ProjectedTarget& patterns, const ObservationSet& obs,
                                     std::array<double, 3>* detected_posterior,
                                     BestPattern* best_pattern = nullptr) const noexcept;

 private:
  // r_ij of the model above (0 when beyond the gate).
  [[nodiscard]] double ratio(const ProjectedPattern& p, const Observation& o) const noexcept;

  double inv_two_sigma_px2_ = 0.0;
  double inv_two_sigma_r2_ = 0.0;
  double inv_four_sigma_s2_ = 0.0;  // 0: the outline term is off
  double position_scale_ = 0.0;     // A / (2 pi sigma_px^2 lambda)
  double radius_scale_ = 0.0;       // kClutterLogRadiusRange / (sqrt(2 pi) sigma_r)
  double role_match_ = 0.0;
  double role_mismatch_ = 0.0;
};

}  // namespace ssl::tracking
