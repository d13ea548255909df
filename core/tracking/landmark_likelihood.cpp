// LandmarkLikelihood: per-pattern data-association likelihood with clutter and misses.
#include "tracking/landmark_likelihood.hpp"

#include <cmath>
#include <numbers>

namespace ssl::tracking {
namespace {

// Terms whose exponent exceeds this are dropped: e^-40 ~ 4e-18, far below what
// (1 - d_i) >= 0.01 lets matter, and it skips the exp() of distant landmarks.
constexpr double kMaxExponent = 40.0;

bool isLarge(PatternRole r) { return r == PatternRole::kLarge; }

}  // namespace

LandmarkLikelihood::LandmarkLikelihood(const TrackerConfig& config, int image_width,
                                       int image_height) noexcept {
  const double s_px = config.pixel_sigma_px;
  const double s_r = config.radius_log_sigma;
  inv_two_sigma_px2_ = 1.0 / (2.0 * s_px * s_px);
  inv_two_sigma_r2_ = 1.0 / (2.0 * s_r * s_r);
  const double area = static_cast<double>(image_width) * static_cast<double>(image_height);
  position_scale_ =
      area / (2.0 * std::numbers::pi * s_px * s_px * config.false_landmarks_per_frame);
  radius_scale_ = kClutterLogRadiusRange / (std::sqrt(2.0 * std::numbers::pi) * s_r);
  role_match_ = 2.0 * (1.0 - config.role_error_probability);
  role_mismatch_ = 2.0 * config.role_error_probability;
}

double LandmarkLikelihood::logLikelihood(const ProjectedTarget& patterns, const ObservationSet& obs,
                                         std::array<double, 3>* detected_posterior) const noexcept {
  double log_l = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const ProjectedPattern& p = patterns[i];
    const double d = p.detect_probability;
    if (detected_posterior != nullptr) (*detected_posterior)[i] = 0.0;
    if (!(d > 0.0)) continue;  // L_i = 1: this particle expects nothing of the pattern
    const LandmarkRole same = isLarge(p.role) ? LandmarkRole::kLarge : LandmarkRole::kSmall;
    double sum = 0.0;
    for (int j = 0; j < obs.count; ++j) {
      const Observation& o = obs.items[static_cast<std::size_t>(j)];
      double e = (o.centre_px - p.centre_px).squaredNorm() * inv_two_sigma_px2_;
      if (e > kMaxExponent) continue;
      double scale = position_scale_;
      if (o.has_radius) {
        const double dr = o.log_radius - p.log_radius;
        e += dr * dr * inv_two_sigma_r2_;
        if (e > kMaxExponent) continue;
        scale *= radius_scale_;
      }
      if (o.role != LandmarkRole::kUnknown) scale *= o.role == same ? role_match_ : role_mismatch_;
      sum += scale * std::exp(-e);
    }
    const double detected = d * sum;
    const double l_i = (1.0 - d) + detected;
    log_l += std::log(l_i);
    if (detected_posterior != nullptr) (*detected_posterior)[i] = detected / l_i;
  }
  return log_l;
}

}  // namespace ssl::tracking
