// ParticleFilter: the frame's landmarks, the weighing by their likelihood, the support measures.
#include <algorithm>
#include <cmath>

#include "tracking/particle_filter.hpp"

namespace ssl::tracking {
namespace {

// A pattern supports the track (loss, TrackEstimate::num_supported) when the posterior
// explains a landmark with it and the prediction gave that explanation at least this share
// of its mass. Not "more than half of the predicted mass": that share is the prior mass
// within a few pixel sigmas of the landmark, and it falls below one half whenever the
// prediction is wider than that in pixels, which it is near the target (measured in the
// closed loop, scenario C: below 1.75 m, with the three landmarks detected within 1-4 px of
// the predicted mean and a prediction 10-14 px wide, the share fell to zero support and the
// controller lost the target 2 m before contact).
constexpr double kSupportMinPredictedShare = 0.1;

// ...or when a landmark lies within this fraction of the pattern's predicted radius of its
// predicted mean (prior weights). Close to the target the prediction's spread in pixels grows
// as 1 / range (the vehicle's unmeasured motion, 0.3 m/s 1-sigma, is 17 px per frame at
// 0.45 m) while the likelihood's gate does not, so the prediction's share within the gate
// falls below 10% with the landmarks detected where predicted (measured, scenario D: three
// landmarks within 10 px of a 20-30 px wide prediction counted as none from 0.40 m, and the
// blind docking began 0.1 m early). Half a radius is the detector's own notion of "the same
// pattern", and far away, where clutter could feed a spreading cloud, it is a few pixels.
constexpr double kSupportGateRadiusFraction = 0.5;

}  // namespace

void ParticleFilter::prepareObservations(const LandmarkList& landmarks) {
  obs_.count = 0;
  const int n = std::clamp(landmarks.count, 0, LandmarkList::kCapacity);
  // Insertion by score into a fixed array: at most 32 items, no allocation.
  std::array<const Landmark*, LandmarkList::kCapacity> sorted{};
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Landmark& l = landmarks[i];
    if (!std::isfinite(l.x) || !std::isfinite(l.y)) {
      ++counters_.rejected_landmarks;
      continue;
    }
    int pos = m;
    while (pos > 0 && sorted[static_cast<std::size_t>(pos - 1)]->score < l.score) {
      sorted[static_cast<std::size_t>(pos)] = sorted[static_cast<std::size_t>(pos - 1)];
      --pos;
    }
    sorted[static_cast<std::size_t>(pos)] = &l;
    ++m;
  }
  if (m > config_.max_landmarks) {
    counters_.rejected_landmarks += static_cast<std::uint64_t>(m - config_.max_landmarks);
    m = config_.max_landmarks;
  }
  for (int i = 0; i < m; ++i) {
    const Landmark& l = *sorted[static_cast<std::size_t>(i)];
    Observation& o = obs_.items[static_cast<std::size_t>(i)];
    o.centre_px = Eigen::Vector2d(l.x, l.y);
    o.has_radius = std::isfinite(l.radius_px) && l.radius_px > 0.0F;
    o.log_radius = o.has_radius ? std::log(double{l.radius_px}) : 0.0;
    o.role = l.role;
    // An outline that reaches the frame's edge was fitted partly to rays that left the image
    // (a pattern cut by the edge, as in the last metre): its shape is not the pattern's
    // (measured: one such outline at 0.85 m sent scenario D seed 3's dock 0.15 m off).
    const double w = projector_.camera().intrinsics().width;
    const double h = projector_.camera().intrinsics().height;
    const double reach = l.radius_px;
    const double lx = l.x;
    const double ly = l.y;
    const bool inside =
        lx - reach >= 0.0 && lx + reach <= w - 1.0 && ly - reach >= 0.0 && ly + reach <= h - 1.0;
    o.has_shape = o.has_radius && inside && std::isfinite(l.minor_px) && l.minor_px > 0.0F &&
                  l.minor_px <= l.radius_px && std::isfinite(l.axis_angle_rad);
    if (o.has_shape) {
      const double c = std::cos(double{l.axis_angle_rad});
      const double s = std::sin(double{l.axis_angle_rad});
      const double ratio = double{l.minor_px} / double{l.radius_px};
      // V diag(1, ratio) V^T, V the rotation by the major axis' angle.
      o.shape << c * c + ratio * s * s, (1.0 - ratio) * c * s, (1.0 - ratio) * c * s,
          s * s + ratio * c * c;
    }
  }
  obs_.count = m;
}

void ParticleFilter::weigh() noexcept {
  ProjectedTarget projected;
  double in_view = 0.0;
  RoiSums prior{};  // the prediction's pixels (prior weights), for the support gate
  const std::size_t n = particles_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles_[k];
    projector_.project(p.q_vehicle_target, p.t_vehicle_target_m, projected);
    const bool expects = projected[0].detect_probability > 0.0 ||
                         projected[1].detect_probability > 0.0 ||
                         projected[2].detect_probability > 0.0;
    if (expects) in_view += weights_[k];  // weights_ still hold the prior here
    log_weights_[k] += likelihood_.logLikelihood(projected, obs_, &detected_[k], &best_pattern_[k]);
    for (std::size_t i = 0; i < 3; ++i) {
      pixels_[k][i] =
          PatternPixel{projected[i].centre_px, projected[i].radius_px, projected[i].projects};
    }
    prior.add(pixels_[k], weights_[k]);
  }
  prior_in_view_ = in_view;
  // Two measures of support. For loss and for the output, the posterior's, but only where
  // the *predicted* particles (prior weights) gave the explanation some mass
  // (kSupportMinPredictedShare): under the posterior alone, any landmark that a few stray
  // particles of a spreading cloud happen to explain counts, and a lost track feeds on
  // clutter (measured: with one false landmark per frame, loss came 3.6-7 s instead of 3 s
  // after the target was removed, or never). For the track's own
  // decisions (confirmation, redraws, roll), the posterior share: what the particles now
  // say, which is what they were tuned on (measured: the prior share there broke the
  // search-and-home sequences, worst 5.4% of range clean and far beyond 10% with clutter).
  std::array<double, 3> predicted{};
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) predicted[i] += weights_[k] * detected_[k][i];
  }
  normalise();
  support_ = {};
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) support_[i] += weights_[k] * detected_[k][i];
  }
  num_supported_ = 0;
  num_predicted_supported_ = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    num_supported_ += support_[i] > 0.5 ? 1 : 0;
    num_predicted_supported_ += support_[i] > 0.5 && (predicted[i] >= kSupportMinPredictedShare ||
                                                      landmarkNearPrediction(prior, i))
                                    ? 1
                                    : 0;
  }
  roi_sums_ = RoiSums{};
  for (std::size_t k = 0; k < n; ++k) roi_sums_.add(pixels_[k], weights_[k]);
  roi_sums_valid_ = true;
}

bool ParticleFilter::landmarkNearPrediction(const RoiSums& prior, std::size_t i) const noexcept {
  if (!(prior.weight[i] > 0.0)) return false;
  const Eigen::Vector2d mean = prior.centre[i] / prior.weight[i];
  const double gate = kSupportGateRadiusFraction * prior.radius[i] / prior.weight[i];
  for (int j = 0; j < obs_.count; ++j) {
    if ((obs_.items[static_cast<std::size_t>(j)].centre_px - mean).norm() <= gate) return true;
  }
  return false;
}

void ParticleFilter::RoiSums::add(const std::array<PatternPixel, 3>& px, double w) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!px[i].projects) continue;
    weight[i] += w;
    centre[i] += w * px[i].centre_px;
    squared[i] += w * px[i].centre_px.squaredNorm();
    radius[i] += w * px[i].radius_px;
  }
}

void ParticleFilter::normalise() noexcept {
  const double max_lw = *std::max_element(log_weights_.begin(), log_weights_.end());
  double sum = 0.0;
  for (std::size_t k = 0; k < log_weights_.size(); ++k) {
    log_weights_[k] -= max_lw;  // keeps them bounded; the best is 0, so sum >= 1
    weights_[k] = std::exp(log_weights_[k]);
    sum += weights_[k];
  }
  double sum_sq = 0.0;
  for (double& w : weights_) {
    w /= sum;
    sum_sq += w * w;
  }
  ess_fraction_ = 1.0 / (sum_sq * static_cast<double>(weights_.size()));
}

}  // namespace ssl::tracking
