// LandmarkLikelihood: how well one particle's predicted patterns explain a frame's landmarks.
#pragma once

#include <Eigen/Core>
#include <array>

#include "ssl/landmark.hpp"
#include "tracking/target_projector.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::tracking {

// A landmark prepared for the likelihood (the filter fills these once per update).
struct Observation {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double log_radius = 0.0;
  bool has_radius = false;  // the detector measured a radius (radius_px > 0)
  LandmarkRole role = LandmarkRole::kUnknown;
};

struct ObservationSet {
  std::array<Observation, LandmarkList::kCapacity> items{};
  int count = 0;
};

// The model. Each pattern i that the particle predicts detectable (probability d_i, see
// ProjectedPattern) produces at most one landmark, near its predicted centre and radius;
// false landmarks arrive at false_landmarks_per_frame (lambda) per frame, uniform over the
// image (area A) and over log radius (kClutterLogRadiusRange). Treating the three patterns
// as independent (what makes the cost linear in patterns x landmarks), the likelihood ratio
// of the frame against "every landmark is clutter" is, per pattern, the probabilistic data
// association form
//   L_i = (1 - d_i) + d_i sum_j g_ij / (lambda c),
//   g_ij / (lambda c) = A N2(x_j - u_i; sigma_px) * kClutterLogRadiusRange N(log r_j -
//                       log rhat_i; sigma_r) * role_ij / lambda,
// and the particle's log-weight is sum_i log L_i. Why this form:
//  - no assumed order: every landmark is tried against every pattern (a sum, so a landmark
//    between two patterns supports both a little rather than one by a hard choice);
//  - false landmarks: a landmark far from every pattern adds ~0 to every sum, so it neither
//    helps nor hurts any particle (the outlier term of the mixture is the constant);
//  - missed detections: a pattern with no landmark costs (1 - d_i), not zero;
//  - roles are evidence, not truth: role_ij = 2 (1 - e) when the landmark's role is the
//    pattern's, 2 e when it is the other one, 1 when unknown (against clutter that says large
//    or small equally often), e = role_error_probability;
//  - radii: the apparent radius measures each pattern's depth independently, which is what
//    tells the large pattern from a small one and the P3P mirror solutions apart;
//  - negative information: a particle that puts a detectable pattern where nothing was seen
//    loses (1 - d_i) against one that puts it out of view, so an empty frame is evidence too.
// The posterior probability that pattern i was detected, d_i S_i / L_i, is what counts a
// pattern as supported.
class LandmarkLikelihood {
 public:
  // Clutter radii: uniform in log radius over [2 px, 200 px].
  static constexpr double kClutterLogRadiusRange = 4.605170185988091;  // log(100)

  LandmarkLikelihood(const TrackerConfig& config, int image_width, int image_height) noexcept;

  // Log likelihood ratio of the observations given the particle's patterns. When
  // `detected_posterior` is given it receives, per pattern, the probability that one of the
  // landmarks is that pattern's detection. Allocates nothing.
  [[nodiscard]] double logLikelihood(const ProjectedTarget& patterns, const ObservationSet& obs,
                                     std::array<double, 3>* detected_posterior) const noexcept;

 private:
  double inv_two_sigma_px2_ = 0.0;
  double inv_two_sigma_r2_ = 0.0;
  double position_scale_ = 0.0;  // A / (2 pi sigma_px^2 lambda)
  double radius_scale_ = 0.0;    // kClutterLogRadiusRange / (sqrt(2 pi) sigma_r)
  double role_match_ = 0.0;
  double role_mismatch_ = 0.0;
};

}  // namespace ssl::tracking
