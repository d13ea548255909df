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
  const double s_s = config.outline_sigma;
  // (|dS|_F / sqrt 2)^2 / (2 s^2) = |dS|_F^2 / (4 s^2).
  inv_four_sigma_s2_ = s_s > 0.0 ? 1.0 / (4.0 * s_s * s_s) : 0.0;
  const double area = static_cast<double>(image_width) * static_cast<double>(image_height);
  position_scale_ =
      area / (2.0 * std::numbers::pi * s_px * s_px * config.false_landmarks_per_frame);
  radius_scale_ = kClutterLogRadiusRange / (std::sqrt(2.0 * std::numbers::pi) * s_r);
  role_match_ = 2.0 * (1.0 - config.role_error_probability);
  role_mismatch_ = 2.0 * config.role_error_probability;
}

double LandmarkLikelihood::ratio(const ProjectedPattern& p, const Observation& o) const noexcept {
  double e = (o.centre_px - p.centre_px).squaredNorm() * inv_two_sigma_px2_;
  if (e > kMaxExponent) return 0.0;
  double scale = position_scale_;
  if (o.has_radius) {
    const double dr = o.log_radius - p.log_radius;
    e += dr * dr * inv_two_sigma_r2_;
    if (e > kMaxExponent) return 0.0;
    scale *= radius_scale_;
  }
  if (inv_four_sigma_s2_ > 0.0 && o.has_shape && p.has_shape) {
    e += (o.shape - p.shape).squaredNorm() * inv_four_sigma_s2_;
    if (e > kMaxExponent) return 0.0;
  }
  if (o.role != LandmarkRole::kUnknown) {
    const bool same = (o.role == LandmarkRole::kLarge) == isLarge(p.role);
    scale *= same ? role_match_ : role_mismatch_;
  }
  return scale * std::exp(-e);
}

double LandmarkLikelihood::logLikelihood(const ProjectedTarget& patterns, const ObservationSet& obs,
                                         std::array<double, 3>* detected_posterior,
                                         BestPattern* best_pattern) const noexcept {
  std::array<double, 3> d{};
  std::array<bool, 3> expected{};
  for (std::size_t i = 0; i < 3; ++i) {
    d[i] = patterns[i].detect_probability;
    expected[i] = d[i] > 0.0;
  }
  // Per-pattern sums S_i = sum_j r_ij, pairwise C_ab = sum_j r_aj r_bj (one landmark taken
  // by two patterns) and the triple T = sum_j r_0j r_1j r_2j: what the exclusion needs.
  if (best_pattern != nullptr) best_pattern->fill(-1);
  std::array<double, 3> sum{};
  double c01 = 0.0;
  double c02 = 0.0;
  double c12 = 0.0;
  double triple = 0.0;
  for (int j = 0; j < obs.count; ++j) {
    const Observation& o = obs.items[static_cast<std::size_t>(j)];
    const double r0 = expected[0] ? ratio(patterns[0], o) : 0.0;
    const double r1 = expected[1] ? ratio(patterns[1], o) : 0.0;
    const double r2 = expected[2] ? ratio(patterns[2], o) : 0.0;
    if (best_pattern != nullptr && j < kAssociated) {
      std::int8_t best = -1;
      double best_w = 0.0;
      const std::array<double, 3> r{r0, r1, r2};
      for (std::size_t i = 0; i < 3; ++i) {
        const double w = d[i] * r[i];
        if (w > 1.0 - d[i] && w > best_w) {
          best_w = w;
          best = static_cast<std::int8_t>(i);
        }
      }
      (*best_pattern)[static_cast<std::size_t>(j)] = best;
    }
    sum[0] += r0;
    sum[1] += r1;
    sum[2] += r2;
    c01 += r0 * r1;
    c02 += r0 * r2;
    c12 += r1 * r2;
    triple += r0 * r1 * r2;
  }
  const std::array<double, 3> m{1.0 - d[0], 1.0 - d[1], 1.0 - d[2]};
  // The sum over matchings, by how many patterns are matched (each term is a sum of
  // non-negative products; the max() only guards the rounding of the subtractions).
  const double none = m[0] * m[1] * m[2];
  const std::array<double, 3> one{d[0] * sum[0] * m[1] * m[2], d[1] * sum[1] * m[0] * m[2],
                                  d[2] * sum[2] * m[0] * m[1]};
  const double two01 = d[0] * d[1] * std::max(0.0, sum[0] * sum[1] - c01) * m[2];
  const double two02 = d[0] * d[2] * std::max(0.0, sum[0] * sum[2] - c02) * m[1];
  const double two12 = d[1] * d[2] * std::max(0.0, sum[1] * sum[2] - c12) * m[0];
  const double three = d[0] * d[1] * d[2] *
                       std::max(0.0, sum[0] * sum[1] * sum[2] - c01 * sum[2] - c02 * sum[1] -
                                         c12 * sum[0] + 2.0 * triple);
  const double l = none + one[0] + one[1] + one[2] + two01 + two02 + two12 + three;
  if (detected_posterior != nullptr) {
    (*detected_posterior)[0] = (one[0] + two01 + two02 + three) / l;
    (*detected_posterior)[1] = (one[1] + two01 + two12 + three) / l;
    (*detected_posterior)[2] = (one[2] + two02 + two12 + three) / l;
  }
  return std::log(l);
}

}  // namespace ssl::tracking
