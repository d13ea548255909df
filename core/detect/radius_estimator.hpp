// RadiusEstimator: a landmark's apparent radius, and how self-similar it really is, from its
// radial profile.
#pragma once

#include <array>

#include "base/image_view.hpp"
#include "base/rect.hpp"

namespace ssl::detect {

struct RadiusEstimate {
  float radius_px = 0.0F;  // 0 when no radius could be measured (the ellipse's major semi-axis)
  // The fitted ellipse's minor semi-axis (px) and the direction of its major axis in the
  // image (rad in [0, pi), from +x towards +y), both 0 when no radius was measured. A tilted
  // circle's minor axis lies along the tilt direction: what ranks the P3P roots (geometry).
  float minor_px = 0.0F;
  float axis_angle_rad = 0.0F;
  // Lower quartile over rays of the correlation between each ray's profile and the ideal
  // pattern at that ray's radius, in [-1, 1]: ~0.9 on a clean pattern, low on things that
  // merely excite the kernel (-1 when the rays' radii are not those of an ellipse).
  float fit = -1.0F;
  // Median over rays of the mean intensity inside 0.3 R, as a fraction of the way from the
  // ink level to the paper level: ~0.5 for a self-similar pattern, sharp or blurred; near 0
  // for a solid interior (a disc, a nested icon), near 1 for an empty one (a ring).
  float inner_level = 0.5F;
};

// The idea. Sampled along rays on a geometric grid rho_k = rho_0 q^k, the self-similar
// pattern s_p(rho / R) is a periodic square wave in k with period log(p) / log(q), and R only
// shifts its phase. For each candidate R on the same grid we correlate every ray's profile
// with the ideal one over rho in [0.3 R, 1.25 R] (the last 0.25 R is the white paper the
// target guarantees around each pattern), with prefix sums so a candidate costs a few
// lookups per band. Each ray gets its own radius (a tilted pattern is an ellipse, and every
// ray through its centre is still self-similar); quartiles over rays ignore the few that
// cross a neighbouring pattern or an occluder. Self-similarity makes R p, R p^2, ... fit as well as
// R (the inner part of a pattern is a smaller pattern), while R / p does not (its outer band would
// be ink where the paper is white): so the estimate is the largest radius whose fit is close to the
// best. Costs ~5k bilinear samples per landmark; allocates nothing (fixed arrays).
class RadiusEstimator {
 public:
  static constexpr int kRays = 16;
  static constexpr float kRho0 = 0.75F;    // px, first sample
  static constexpr float kQ = 1.02F;       // geometric step (2% of the radius)
  static constexpr int kMaxSamples = 320;  // rho up to ~ 430 px
  // Largest spread (upper / lower quartile) of the rays' radii still taken for an ellipse.
  static constexpr float kMaxAxisRatio = 2.5F;
  // Largest RMS relative misfit of the diameters to their ellipse.
  static constexpr float kMaxEllipseResidual = 0.12F;

  explicit RadiusEstimator(double p);

  // Estimates the radius of the pattern centred at (cx, cy) in `image`, reading only pixels
  // inside `valid` (the frame, or the part of it loaded for an ROI), for radii up to
  // max_radius_px.
  RadiusEstimate estimate(ImageView<const float> image, const Rect& valid, float cx, float cy,
                          float max_radius_px);

 private:
  struct EllipseFit {
    bool ok = false;
    float major = 0.0F;  // semi-axes, pixels
    float minor = 0.0F;
    float angle_rad = 0.0F;  // major axis direction in [0, pi)
    float rms_rel = 1.0F;    // RMS of (measured - fitted) / fitted over the diameters
  };
  EllipseFit fitEllipse(const std::array<float, kRays / 2>& diam,
                        const std::array<int, kRays / 2>& ray, int n) const;

  float half_period_k_;  // samples per half period: log(sqrt p) / log(q) (negative p -> abs)
  std::array<float, kMaxSamples> rho_{};  // sample radii rho_0 q^k
  std::array<float, kRays> cos_{};
  std::array<float, kRays> sin_{};
  // Per ray: prefix sums of the sample count, the profile and its square (index k holds
  // the sum of samples 0..k-1), and the number of valid samples.
  std::array<std::array<double, kMaxSamples + 1>, kRays> s0_{};
  std::array<std::array<double, kMaxSamples + 1>, kRays> s1_{};
  std::array<std::array<double, kMaxSamples + 1>, kRays> s2_{};
  std::array<int, kRays> n_valid_{};
  // Per ray and candidate radius index: correlation with the ideal profile.
  static constexpr float kNoFit = -2.0F;
  std::array<std::array<float, kMaxSamples>, kRays> corr_{};
};

}  // namespace ssl::detect
